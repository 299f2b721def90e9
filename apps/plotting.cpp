#include "plotting.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>

#ifndef IDMPC_SOURCE_TOOLS_DIR
#define IDMPC_SOURCE_TOOLS_DIR ""
#endif
#ifndef IDMPC_INSTALL_TOOLS_DIR
#define IDMPC_INSTALL_TOOLS_DIR ""
#endif

namespace idmpc::apps {

std::string toolsDirectory() {
  if (const char* env = std::getenv("IDMPC_TOOLS_DIR"); env != nullptr && *env != '\0') return env;
  const std::string source = IDMPC_SOURCE_TOOLS_DIR;
  if (!source.empty() && std::filesystem::exists(source + "/plot_swingup.py")) return source;
  return IDMPC_INSTALL_TOOLS_DIR;
}

bool plotFigure(const std::string& script, const std::string& csv, const std::string& png,
                const std::string& extra_args) {
  const std::string path = toolsDirectory() + "/" + script;
  if (!std::filesystem::exists("/usr/bin/python3") || !std::filesystem::exists(path)) {
    std::cerr << "idmpc: warning: cannot draw " << png << " (need /usr/bin/python3 and " << path
              << ")\n";
    return false;
  }
  const std::string cmd = "MPLBACKEND=Agg /usr/bin/python3 '" + path + "' '" + csv + "' '" + png +
                          "' " + extra_args;
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "idmpc: warning: plotting failed: " << cmd << "\n";
    return false;
  }
  return true;
}

}  // namespace idmpc::apps
