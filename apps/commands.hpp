#pragma once

#include <CLI/CLI.hpp>

namespace idmpc::apps {

/// `idmpc info MODEL`: the tree, sizes, passive joints, mass and frames of a model.
void addInfoCommand(CLI::App& app);

}  // namespace idmpc::apps
