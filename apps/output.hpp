#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace idmpc::apps {

/// The output folder of one run. The constructor creates `dir` (and its parents) exactly as
/// named: any character the filesystem accepts is kept, none is interpreted. It throws
/// idmpc::Error naming the folder when it is empty, exists as something other than a folder,
/// or cannot be created. The destructor removes every folder the constructor created that is
/// still empty, deepest first, so a run that fails before it writes anything (a missing
/// model) leaves no empty folder behind (README, "Output folders and figures"). A folder that
/// existed before is never removed.
class OutputFolder {
 public:
  explicit OutputFolder(const std::string& dir);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

 private:
  std::vector<std::filesystem::path> created_;  // from `dir` up to its highest new parent
};

/// What became of one figure a command draws.
struct Figure {
  std::string file;    ///< the PNG's name inside the output folder, e.g. "swingup.png"
  bool written = false;
  std::string reason;  ///< why it is missing (empty when written)
};

/// Draws figures by running tools/<script> with the plotting interpreter (a CMake setting,
/// /usr/bin/python3 by default, or $IDMPC_PYTHON as an absolute path) as `interpreter script
/// input output [extra...]`, with an argument vector and no shell, and waits for it. `input`
/// and `output` are made absolute first, so a folder name with a leading '-' is never read as
/// an option; `extra` (the script's own further arguments, e.g. a number) follow them as given.
/// A missing interpreter or script, or a script that fails, is reported on stderr as
/// `idmpc: error: ...` and in the returned figures; it never throws, because the data files
/// are already written and the run itself has not failed.
std::vector<Figure> plotFigures(const std::string& script, const std::string& input,
                                const std::string& output, const std::vector<std::string>& files,
                                const std::vector<std::string>& extra = {});

/// Adds `"figures": [{"file", "written", "reason"}]` to the summary.json at `path`.
void recordFigures(const std::string& path, const std::vector<Figure>& figures);

/// A command's figures of OUT/log.csv into OUT: plotFigures (with `extra`) when `plot`, else
/// each file not written for "--no-plot"; then recordFigures into OUT/summary.json.
void drawLogFigures(bool plot, const std::string& script, const std::string& out,
                    const std::vector<std::string>& files,
                    const std::vector<std::string>& extra = {});

/// The plotting interpreter: $IDMPC_PYTHON when set, else the one configured at build time.
std::string plotInterpreter();

/// The directory of the plotting scripts ($IDMPC_TOOLS_DIR, the source tree's tools/, or the
/// installed share/idmpc/tools).
std::string toolsDirectory();

}  // namespace idmpc::apps
