// libFuzzer harness of the URDF loader (README, "Tests"): loadUrdfFromString on arbitrary
// bytes. The loader's contract (include/idmpc/rbd/urdf.hpp, docs/layers.md "Errors and
// statuses") is that bad input throws idmpc::Error; anything else is a finding: another
// exception, a crash, a sanitizer report, a leak or a run over libFuzzer's -timeout.
// A model that loads must be usable: RNEA and ABA at rest on its neutral configuration
// give finite torques and accelerations, for a fixed base and for a free-flyer root.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "idmpc/error.hpp"
#include "idmpc/rbd/aba.hpp"
#include "idmpc/rbd/configuration.hpp"
#include "idmpc/rbd/data.hpp"
#include "idmpc/rbd/rnea.hpp"
#include "idmpc/rbd/urdf.hpp"

namespace {

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_urdf: %s\n", what);
  std::abort();
}

// Loads with one root joint; when the model loads, runs one RNEA and one ABA at rest.
void loadAndRun(const std::string& xml, idmpc::RootJoint root) {
  idmpc::UrdfOptions options;
  options.root = root;
  idmpc::Model model;
  try {
    model = idmpc::loadUrdfFromString(xml, options, "fuzz.urdf");
  } catch (const idmpc::Error&) {
    return;  // the documented outcome for bad input
  }
  idmpc::Data data(model);
  const idmpc::VectorX q = idmpc::neutralConfiguration(model);
  const idmpc::VectorX zero = idmpc::VectorX::Zero(model.nv);
  // At rest RNEA gives the gravity torque; ABA with that torque must give zero acceleration
  // up to rounding, and both must be finite for a model the loader accepted.
  const idmpc::VectorX tau = idmpc::rnea(model, data, q, zero, zero);
  if (!tau.allFinite()) finding("RNEA at rest is not finite on a model that loaded");
  const idmpc::VectorX& ddq = idmpc::aba(model, data, q, zero, tau);
  if (!ddq.allFinite()) finding("ABA at rest is not finite on a model that loaded");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(bytes), size);
  try {
    loadAndRun(xml, idmpc::RootJoint::Fixed);
    loadAndRun(xml, idmpc::RootJoint::FreeFlyer);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_urdf: exception that is not idmpc::Error: %s\n", e.what());
    std::abort();
  } catch (...) {
    finding("an exception that is not a std::exception");
  }
  return 0;
}
