#include "idmpc/rbd/builders.hpp"

#include <cstdlib>
#include <dlfcn.h>

#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/rbd/robot_file.hpp"
#include "idmpc/rbd/urdf.hpp"

#ifndef IDMPC_SOURCE_MODEL_DIR
#define IDMPC_SOURCE_MODEL_DIR ""
#endif
#ifndef IDMPC_INSTALL_MODEL_DIR
#define IDMPC_INSTALL_MODEL_DIR ""
#endif

namespace idmpc {

Model buildChain(int n, int n_passive) {
  if (n < 1) fail("buildChain: the number of joints must be at least 1, got ", n);
  // The limit (docs/conventions.md, "Models and URDF"): a Data holds about 12 nv^2 doubles
  // (9.6 GB at 10,000 links), and Model::addBody grows each per-dof array by a copy, so that
  // building is quadratic (0.6 s at 10,000 links, minutes at 100,000).
  constexpr int kMaxLinks = 10000;
  if (n > kMaxLinks) {
    fail("buildChain: at most ", kMaxLinks, " links, got ", n,
         " (a Data of n links holds about 12 n^2 doubles, 9.6 GB at ", kMaxLinks, ")");
  }
  if (n_passive < 0 || n_passive > n) {
    fail("buildChain: the number of passive joints must be in [0, ", n, "], got ", n_passive);
  }
  constexpr double kLength = 1.0, kWidth = 0.1, kMass = 1.0;
  const double i_long = kMass * (kLength * kLength + kWidth * kWidth) / 12.0;
  const double i_axial = kMass * (2.0 * kWidth * kWidth) / 12.0;
  const Inertia link = Inertia::FromMassComInertia(
      kMass, Vec3(0.0, 0.0, 0.5 * kLength), Vec3(i_long, i_long, i_axial).asDiagonal());
  Model model;
  int parent = 0;
  for (int k = 1; k <= n; ++k) {
    const SE3 placement(Mat3::Identity(), Vec3(0.0, 0.0, k == 1 ? 0.0 : kLength));
    parent = model.addBody(parent, JointKind::Revolute, Vec3::UnitY(), placement, link,
                           "joint" + std::to_string(k), "link" + std::to_string(k));
  }
  model.addFrame(Frame{"tip", parent, SE3(Mat3::Identity(), Vec3(0.0, 0.0, kLength)),
                       FrameKind::Operational});
  for (int k = n - n_passive + 1; k <= n; ++k) model.setPassive("joint" + std::to_string(k));
  // Limits (docs/conventions.md, "Models and URDF"): the joints turn freely (no position
  // range); |v| <= 10 rad/s; joint k's effort twice the torque that holds the n - k + 1 links
  // after it horizontal, m g l (n - k + 1)^2 / 2 (157 N m at the arm's first joint, above
  // the 70 N m peak of its unconstrained swing-up).
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= n; ++k) {
    const double links = n - k + 1;
    model.setLimits("joint" + std::to_string(k), -inf, inf, 10.0,
                    kMass * model.gravity.norm() * kLength * links * links);
  }
  return model;
}

namespace {
bool isDirectory(const std::string& path) {
  std::ifstream probe(path + "/README.md");
  return static_cast<bool>(probe);
}
}  // namespace

std::string modelDirectory() {
  if (const char* env = std::getenv("IDMPC_MODEL_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  // An installed library finds the models beside it, wherever the prefix was moved:
  // <prefix>/lib/libidmpc_rbd.so and <prefix>/share/idmpc/models.
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&modelDirectory), &info) != 0 && info.dli_fname != nullptr) {
    std::string lib = info.dli_fname;
    const std::size_t slash = lib.find_last_of('/');
    if (slash != std::string::npos) {
      const std::string beside = lib.substr(0, slash) + "/../share/idmpc/models";
      if (isDirectory(beside)) return beside;
    }
  }
  const std::string source = IDMPC_SOURCE_MODEL_DIR;
  if (!source.empty() && isDirectory(source)) return source;
  return IDMPC_INSTALL_MODEL_DIR;
}

Model loadModel(const std::string& spec, bool strict) {
  UrdfOptions options;
  options.strict = strict;
  if (isRobotFile(spec)) return loadRobotFile(spec, strict).model;
  if (spec.rfind("chain:", 0) == 0) {
    std::vector<int> parts;
    std::stringstream ss(spec.substr(6));
    std::string item;
    while (std::getline(ss, item, ':')) {
      try {
        size_t used = 0;
        parts.push_back(std::stoi(item, &used));
        if (used != item.size()) throw std::invalid_argument(item);
      } catch (const std::exception&) {
        fail("model '", spec, "': '", item, "' is not an integer (use chain:N or chain:N:P)");
      }
    }
    if (parts.empty() || parts.size() > 2) {
      fail("model '", spec, "': use chain:N or chain:N:P");
    }
    return buildChain(parts[0], parts.size() > 1 ? parts[1] : 0);
  }
  if (spec == "arm") return buildChain(4, 1);
  if (spec == "anymal") {
    options.root = RootJoint::FreeFlyer;
    return loadUrdf(modelDirectory() + "/anymal/anymal.urdf", options);
  }
  if (spec == "odd") return loadUrdf(modelDirectory() + "/test/odd_joints.urdf", options);
  const std::string suffix = "@floating";
  if (spec.size() > suffix.size() &&
      spec.compare(spec.size() - suffix.size(), suffix.size(), suffix) == 0) {
    options.root = RootJoint::FreeFlyer;
    return loadUrdf(spec.substr(0, spec.size() - suffix.size()), options);
  }
  if (spec.size() > 5 && spec.compare(spec.size() - 5, 5, ".urdf") == 0) return loadUrdf(spec, options);
  fail("unknown model '", spec,
       "': use chain:N[:P], arm, anymal, odd, a path to a .urdf file (add @floating for a "
       "free-flyer root), or a robot file (.yaml)");
}

}  // namespace idmpc
