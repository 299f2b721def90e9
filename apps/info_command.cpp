#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "idmpc/rbd/builders.hpp"

namespace idmpc::apps {

void addInfoCommand(CLI::App& app) {
  auto models = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Print a model: its tree, nq, nv, passive joints, total mass and frames");
  cmd->add_option("model", *models,
                  "chain:N[:P], arm, anymal, odd, or a URDF path (append @floating for a "
                  "free-flyer root)")
      ->required();
  cmd->callback([models] {
    std::cout << "model directory " << modelDirectory() << "\n";
    for (const std::string& spec : *models) {
      const Model model = loadModel(spec);
      std::cout << "model " << spec << "\n" << model.describe() << "\n";
    }
  });
}

}  // namespace idmpc::apps
