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
/// `idmpc main`: the README's main job (the swing-up by all three formulations).
void addMainCommand(CLI::App& app);

/// The value of --derivatives: true for "vjp", false for "matrix"; anything else is an
/// idmpc::Error naming the command.
bool parseDerivatives(const char* command, const std::string& value);

}  // namespace idmpc::apps
