#pragma once

#include <string>

namespace idmpc::apps {

/// Runs tools/<script> with Debian's /usr/bin/python3 (matplotlib, Agg backend) on a CSV and
/// writes a PNG. Prints a warning and returns false when Python or matplotlib is missing.
bool plotFigure(const std::string& script, const std::string& csv, const std::string& png,
                const std::string& extra_args = "");

/// The directory of the plotting scripts ($IDMPC_TOOLS_DIR, the source tree's tools/, or the
/// installed share/idmpc/tools).
std::string toolsDirectory();

}  // namespace idmpc::apps
