#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace idmpc::apps {

/// `idmpc info MODEL`: the tree, sizes, passive joints, mass and frames of a model.
void addInfoCommand(CLI::App& app);
/// `idmpc swingup`: the four-link arm experiment.
void addSwingUpCommand(CLI::App& app);
/// `idmpc sweep`: Tables 1 and 2.
void addSweepCommand(CLI::App& app);
/// `idmpc twist`: ANYmal twisting in MuJoCo.
void addTwistCommand(CLI::App& app);
/// `idmpc walk`: ANYmal walking in MuJoCo.
void addWalkCommand(CLI::App& app);
/// `idmpc main`: the README's main job (the swing-up by all three formulations).
void addMainCommand(CLI::App& app);

/// In a build without MuJoCo, the command `name` (twist, walk): it takes any arguments and
/// fails saying that it needs MuJoCo.
void addMujocoOnlyCommand(CLI::App& app, const std::string& name, const std::string& description);

}  // namespace idmpc::apps
