#include <iostream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/rbd/robot_file.hpp"
#include "idmpc/rbd/srdf.hpp"

namespace idmpc::apps {

namespace {

// The group states of an SRDF (name, group, each joint's values) and the number of disabled
// collision pairs; with a model, the joints of each state that the model does not have.
void printSrdf(std::ostream& os, const Srdf& srdf, const Model* model) {
  os << "srdf " << srdf.source << " (robot '" << srdf.robot << "'): group states "
     << srdf.group_states.size() << ", disabled collision pairs " << srdf.disabled_collisions.size()
     << "\n";
  const auto precision = os.precision(12);
  for (const SrdfGroupState& state : srdf.group_states) {
    os << "  state " << state.name << " (group " << state.group << "), "
       << state.joint_values.size() << " joints:\n";
    std::vector<std::string> missing;
    for (const auto& [joint, values] : state.joint_values) {
      os << "    " << joint;
      for (double x : values) os << " " << x;
      os << "\n";
      const bool root = joint == "root_joint" && model != nullptr && model->hasFreeFlyerRoot();
      if (model != nullptr && !model->hasJoint(joint) && !root) missing.push_back(joint);
    }
    if (!missing.empty()) {
      os << "    not in the model (skipped):";
      for (const std::string& joint : missing) os << " " << joint;
      os << "\n";
    }
  }
  os.precision(precision);
}

}  // namespace

void addInfoCommand(CLI::App& app) {
  auto models = std::make_shared<std::vector<std::string>>();
  auto strict = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "info", "Print a model: its tree, nq, nv, passive joints, total mass and frames");
  cmd->add_option("model", *models,
                  "chain:N[:P], arm, anymal, odd, a URDF path (append @floating for a "
                  "free-flyer root), or a robot file (.yaml)")
      ->required();
  cmd->add_flag("--strict", *strict, "Every loader warning is an error");
  auto srdf_path = std::make_shared<std::string>();
  cmd->add_option("--srdf", *srdf_path,
                  "An SRDF file: print its group states and the number of disabled collision "
                  "pairs after each model");
  cmd->callback([models, strict, srdf_path] {
    // Read before any model, so that an unreadable SRDF fails before the output starts.
    std::optional<Srdf> srdf;
    if (!srdf_path->empty()) srdf = readSrdf(*srdf_path);
    std::cout << "model directory " << modelDirectory() << "\n";
    for (const std::string& spec : *models) {
      if (isRobotFile(spec)) {
        const RobotDescription robot = loadRobotFile(spec, *strict);
        std::cout << robot.describe() << "\n";
        if (srdf) printSrdf(std::cout, *srdf, &robot.model);
        continue;
      }
      const Model model = loadModel(spec, *strict);
      std::cout << "model " << spec << "\n" << model.describe() << "\n";
      if (srdf) printSrdf(std::cout, *srdf, &model);
    }
  });
}

}  // namespace idmpc::apps
