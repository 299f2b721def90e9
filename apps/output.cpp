#include "output.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "idmpc/error.hpp"
#include "idmpc/experiments/output_file.hpp"
#include "process.hpp"

#ifndef IDMPC_SOURCE_TOOLS_DIR
#define IDMPC_SOURCE_TOOLS_DIR ""
#endif
#ifndef IDMPC_INSTALL_TOOLS_DIR
#define IDMPC_INSTALL_TOOLS_DIR ""
#endif
#ifndef IDMPC_PLOT_PYTHON
#define IDMPC_PLOT_PYTHON "/usr/bin/python3"
#endif

namespace idmpc::apps {

namespace fs = std::filesystem;

OutputFolder::OutputFolder(const std::string& dir) {
  if (dir.empty()) fail("the output folder (--out) must not be empty");
  std::error_code ec;
  const fs::path path(dir);
  if (fs::exists(path, ec) && !fs::is_directory(path, ec)) {
    fail("the output folder '", dir, "' exists and is not a folder");
  }
  // The levels this run adds: the folder and each missing parent above it.
  for (fs::path p = path; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created_.push_back(p);
    if (p == p.parent_path()) break;
  }
  fs::create_directories(path, ec);
  if (ec) {
    created_.clear();  // nothing of ours to tidy: whatever exists now was made by someone else
    fail("cannot create the output folder '", dir, "': ", ec.message());
  }
}

OutputFolder::~OutputFolder() {
  // Only what this run created and left empty goes: a run that wrote any file keeps its
  // folder whether it succeeded or not.
  for (const fs::path& p : created_) {
    std::error_code ec;
    if (fs::is_directory(p, ec) && fs::is_empty(p, ec) && !ec) fs::remove(p, ec);
  }
}

std::string plotInterpreter() {
  if (const char* env = std::getenv("IDMPC_PYTHON"); env != nullptr && *env != '\0') return env;
  return IDMPC_PLOT_PYTHON;
}

std::string toolsDirectory() {
  if (const char* env = std::getenv("IDMPC_TOOLS_DIR"); env != nullptr && *env != '\0') return env;
  // An installed program finds the scripts beside it, wherever the prefix was moved:
  // <prefix>/bin/idmpc and <prefix>/share/idmpc/tools.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = exe.parent_path().parent_path() / "share" / "idmpc" / "tools";
    if (fs::exists(beside / "plot_swingup.py", ec)) return beside.string();
  }
  const std::string source = IDMPC_SOURCE_TOOLS_DIR;
  if (!source.empty() && fs::exists(source + "/plot_swingup.py")) return source;
  return IDMPC_INSTALL_TOOLS_DIR;
}

namespace {
std::vector<Figure> missing(const std::vector<std::string>& files, const std::string& reason) {
  std::vector<Figure> figures;
  for (const std::string& f : files) figures.push_back({f, false, reason});
  std::string names;
  for (const std::string& f : files) names += (names.empty() ? "" : ", ") + f;
  std::cerr << "idmpc: error: cannot draw " << names << ": " << reason
            << " (the data files are written)\n";
  return figures;
}
}  // namespace

std::vector<Figure> plotFigures(const std::string& script, const std::string& input,
                                const std::string& output, const std::vector<std::string>& files,
                                const std::vector<std::string>& extra) {
  const std::string python = plotInterpreter();
  if (python.empty() || python[0] != '/') {
    return missing(files, "the plotting interpreter must be an absolute path, got '" + python +
                              "' (IDMPC_PYTHON)");
  }
  std::error_code ec;
  if (!fs::exists(python, ec)) {
    return missing(files, "the plotting interpreter " + python +
                              " does not exist (install python3-matplotlib, or set IDMPC_PYTHON)");
  }
  const std::string path = toolsDirectory() + "/" + script;
  if (!fs::exists(path, ec)) {
    return missing(files, "the plotting script " + path + " does not exist (IDMPC_TOOLS_DIR)");
  }
  const std::string in = fs::absolute(input, ec).string();
  const std::string out = fs::absolute(output, ec).string();
  std::vector<std::string> argv = {python, path, in, out};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const ProcessResult r = runProcess(argv);
  if (!r.succeeded()) {
    return missing(files, python + " " + script + " " + r.describe() +
                              (r.started ? " (is python3-matplotlib installed?)" : ""));
  }
  std::vector<Figure> figures;
  for (const std::string& f : files) figures.push_back({f, true, ""});
  return figures;
}

void recordFigures(const std::string& path, const std::vector<Figure>& figures) {
  nlohmann::json j;
  {
    std::ifstream in(path);
    if (!in) fail("cannot read '", path, "' to record its figures");
    try {
      in >> j;
    } catch (const nlohmann::json::exception& e) {
      fail("cannot parse '", path, "': ", e.what());
    }
  }
  nlohmann::json list = nlohmann::json::array();
  for (const Figure& f : figures) {
    list.push_back({{"file", f.file}, {"written", f.written}, {"reason", f.reason}});
  }
  j["figures"] = list;
  experiments::writeOutputFile("", path, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
}

void drawLogFigures(bool plot, const std::string& script, const std::string& out,
                    const std::vector<std::string>& files, const std::vector<std::string>& extra) {
  std::vector<Figure> figures;
  if (plot) {
    figures = plotFigures(script, out + "/log.csv", out, files, extra);
  } else {
    for (const std::string& f : files) figures.push_back({f, false, "--no-plot"});
  }
  recordFigures(out + "/summary.json", figures);
}

}  // namespace idmpc::apps
