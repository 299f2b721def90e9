// `idmpc swingup`: the paper's first experiment, with every setting from the command line or
// a YAML file (keys as the option names, e.g. `kmax: 5`).

#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>

#include <yaml-cpp/yaml.h>

#include "commands.hpp"
#include "idmpc/experiments/swingup_experiment.hpp"
#include "idmpc/error.hpp"
#include "output.hpp"

namespace idmpc::apps {

using namespace idmpc::experiments;

namespace {
struct SwingUpOptions {
  std::string formulation = "id";
  std::string out = "out/swingup";
  std::string config;
  bool no_plot = false;
  std::string derivatives = "vjp";
  SwingUpSettings s;
};

void applyYaml(const std::string& path, SwingUpOptions& o) {
  YAML::Node y;
  try {
    y = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    fail("swingup: cannot read config '", path, "': ", e.what());
  }
  SwingUpSettings& s = o.s;
  for (const auto& kv : y) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    try {
      if (key == "formulation") o.formulation = v.as<std::string>();
      else if (key == "duration") s.duration = v.as<double>();
      else if (key == "N") s.N = v.as<int>();
      else if (key == "kmax") s.kmax = v.as<int>();
      else if (key == "Tf") s.Tf = v.as<double>();
      else if (key == "alpha") s.alpha = v.as<double>();
      else if (key == "sampling_period") s.sampling_period = v.as<double>();
      else if (key == "h") s.h = v.as<double>();
      else if (key == "zeta") s.zeta = v.as<double>();
      else if (key == "Qq") s.Qq = v.as<double>();
      else if (key == "Qv") s.Qv = v.as<double>();
      else if (key == "Qa") s.Qa = v.as<double>();
      else if (key == "R") s.R = v.as<double>();
      else if (key == "q0") s.q0 = v.as<std::vector<double>>();
      else if (key == "ipopt_tol") s.ipopt_tol = v.as<double>();
      else if (key == "derivatives") o.derivatives = v.as<std::string>();
      else if (key == "plant") s.plant = v.as<std::string>();
      else fail("swingup: unknown key '", key, "' in config '", path, "'");
    } catch (const YAML::Exception& e) {
      fail("swingup: config '", path, "': key '", key, "': ", e.what());
    }
  }
}
}  // namespace

void printSwingUpTable(const std::vector<SwingUpSummary>& rows, std::ostream& os) {
  os << "\n| formulation | success | upright from [s] | final |q| [rad] | mean update [ms] "
        "| median | p99 | max | mean ||F|| | updates |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SwingUpSummary& r : rows) {
    os << "| " << r.formulation << " | " << (r.success ? "yes" : "no") << " | "
       << (r.time_to_upright_s >= 0 ? std::to_string(r.time_to_upright_s) : std::string("-"))
       << " | " << std::setprecision(3) << r.final_q_error << " | " << std::fixed
       << std::setprecision(3) << r.mean_update_ms << " | " << r.median_update_ms << " | "
       << r.p99_update_ms << " | " << r.max_update_ms << " | " << std::scientific
       << std::setprecision(2) << r.mean_residual_norm << std::defaultfloat << " | " << r.updates
       << " |\n";
  }
}

SwingUpSummary runSwingUpCommand(SwingUpSettings s, const std::string& out, bool plot) {
  prepareOutputDirectory(out);
  std::vector<SwingUpRow> log;
  std::cerr << "swingup: " << formulationName(s.formulation) << ", " << s.duration
            << " s of simulated time, writing " << out << "\n";
  const SwingUpSummary r = runSwingUp(s, &log, &std::cerr);
  writeSwingUp(out, s, r, log);
  recordFigures(out + "/summary.json",
                plot ? plotFigures("plot_swingup.py", out + "/log.csv", out + "/swingup.png",
                                   {"swingup.png"})
                     : std::vector<Figure>{{"swingup.png", false, "--no-plot"}});
  return r;
}

void addSwingUpCommand(CLI::App& app) {
  auto o = std::make_shared<SwingUpOptions>();
  CLI::App* cmd = app.add_subcommand(
      "swingup", "Swing-up of the four-link arm with a passive tip joint (paper section 4.1)");
  cmd->add_option("--formulation", o->formulation, "id, fd or ipopt")->capture_default_str();
  cmd->add_option("--duration", o->s.duration, "simulated time [s]")->capture_default_str();
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->add_option("--config", o->config, "YAML file with settings (command-line options win)");
  cmd->add_option("--N", o->s.N, "horizon stages")->capture_default_str();
  cmd->add_option("--kmax", o->s.kmax, "GMRES iterations per update")->capture_default_str();
  cmd->add_option("--Tf", o->s.Tf, "final horizon length [s]")->capture_default_str();
  cmd->add_option("--alpha", o->s.alpha, "horizon growth rate [1/s]")->capture_default_str();
  cmd->add_option("--dt", o->s.sampling_period, "sampling period [s]")->capture_default_str();
  cmd->add_option("--h", o->s.h, "forward-difference step")->capture_default_str();
  cmd->add_option("--zeta", o->s.zeta, "continuation stabilisation (0: 1/dt)")->capture_default_str();
  cmd->add_option("--Qq", o->s.Qq, "configuration weight")->capture_default_str();
  cmd->add_option("--Qv", o->s.Qv, "velocity weight")->capture_default_str();
  cmd->add_option("--Qa", o->s.Qa, "acceleration weight")->capture_default_str();
  cmd->add_option("--R", o->s.R, "torque weight")->capture_default_str();
  cmd->add_option("--q0", o->s.q0, "initial configuration (4 angles from upright)");
  cmd->add_option("--ipopt-tol", o->s.ipopt_tol, "Ipopt tolerance")->capture_default_str();
  cmd->add_option("--derivatives", o->derivatives, "vjp or matrix")->capture_default_str();
  cmd->add_option("--plant", o->s.plant, "rbd (ABA + RK4) or mujoco")->capture_default_str();
  cmd->add_flag("--no-plot", o->no_plot, "do not draw swingup.png");
  cmd->callback([o, cmd] {
    if (!o->config.empty()) {
      // The file's values, then the options given explicitly on the command line.
      SwingUpOptions from_file = *o;
      applyYaml(o->config, from_file);
      // Keep the command-line values that were given explicitly.
      auto given = [&](const char* name) { return cmd->get_option(name)->count() > 0; };
      SwingUpOptions merged = from_file;
      if (given("--formulation")) merged.formulation = o->formulation;
      if (given("--duration")) merged.s.duration = o->s.duration;
      if (given("--N")) merged.s.N = o->s.N;
      if (given("--kmax")) merged.s.kmax = o->s.kmax;
      if (given("--Tf")) merged.s.Tf = o->s.Tf;
      if (given("--alpha")) merged.s.alpha = o->s.alpha;
      if (given("--dt")) merged.s.sampling_period = o->s.sampling_period;
      if (given("--h")) merged.s.h = o->s.h;
      if (given("--zeta")) merged.s.zeta = o->s.zeta;
      if (given("--Qq")) merged.s.Qq = o->s.Qq;
      if (given("--Qv")) merged.s.Qv = o->s.Qv;
      if (given("--Qa")) merged.s.Qa = o->s.Qa;
      if (given("--R")) merged.s.R = o->s.R;
      if (given("--q0")) merged.s.q0 = o->s.q0;
      if (given("--ipopt-tol")) merged.s.ipopt_tol = o->s.ipopt_tol;
      if (given("--derivatives")) merged.derivatives = o->derivatives;
      if (given("--plant")) merged.s.plant = o->s.plant;
      *o = merged;
    }
    if (o->derivatives != "vjp" && o->derivatives != "matrix") {
      fail("swingup: --derivatives must be vjp or matrix, got '", o->derivatives, "'");
    }
    o->s.derivatives_vjp = o->derivatives == "vjp";
    o->s.formulation = parseFormulation(o->formulation);
    const SwingUpSummary r = runSwingUpCommand(o->s, o->out, !o->no_plot);
    printSwingUpTable({r}, std::cout);
  });
}

}  // namespace idmpc::apps
