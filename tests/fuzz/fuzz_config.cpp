// libFuzzer harness of the program's YAML settings reader (README, "Tests"):
// idmpc::apps::OptionTable::applyConfigText on arbitrary bytes. The options are declared as
// the commands declare theirs (apps/swingup_command.cpp): integers, numbers, a bool, strings
// and a list of numbers, one of them given on the command line. An idmpc::Error is the
// documented outcome of a bad file (docs/layers.md, "Errors and statuses"); any other
// exception, a crash, a sanitizer report, a leak or a run over libFuzzer's -timeout is a
// finding, and so is a config value that overrides the command line.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "idmpc/error.hpp"
#include "options.hpp"

namespace {

struct Settings {
  int N = 10;
  int kmax = 5;
  double duration = 1.0;
  double sampling_period = 1e-3;
  double alpha = 1.0;
  bool verbose = false;
  std::string out = "out/fuzz";
  std::string plant = "rbd";
  std::vector<double> q0 = {3.14, 0.0, 0.0, 0.0};
};

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_config: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size) {
  const std::string text(reinterpret_cast<const char*>(bytes), size);
  CLI::App app{"fuzz_config"};
  Settings s;
  idmpc::apps::OptionTable table(&app, "fuzz");
  table.add("--N", "N", s.N, "horizon stages");
  table.add("--kmax", "kmax", s.kmax, "GMRES iterations per update");
  table.add("--duration", "duration", s.duration, "simulated time [s]");
  table.add("--dt", "sampling_period", s.sampling_period, "sampling period [s]");
  table.add("--alpha", "alpha", s.alpha, "horizon growth rate [1/s]");
  table.add("--verbose", "verbose", s.verbose, "a bool");
  table.add("--out", "out", s.out, "output directory");
  table.add("--plant", "plant", s.plant, "rbd or mujoco");
  table.add("--q0", "q0", s.q0, "initial configuration");
  // The command line gives --kmax: whatever the text says, it must stay 7.
  const char* argv[] = {"fuzz_config", "--kmax", "7"};
  try {
    app.parse(3, argv);
  } catch (const std::exception& e) {
    finding(std::string("the fixed command line does not parse: ") + e.what());
  }
  try {
    table.applyConfigText(text, "fuzz.yaml");
  } catch (const idmpc::Error&) {
    return 0;  // the documented outcome for bad input
  } catch (const std::exception& e) {
    finding(std::string("exception that is not idmpc::Error: ") + e.what());
  } catch (...) {
    finding("an exception that is not a std::exception");
  }
  if (s.kmax != 7) finding("the config overrode --kmax given on the command line");
  return 0;
}
