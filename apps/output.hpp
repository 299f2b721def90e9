#pragma once

#include <string>
#include <vector>

namespace idmpc::apps {

/// Creates the output folder `dir` (and its parents) exactly as named: any character the
/// filesystem accepts is kept, none is interpreted. Throws idmpc::Error naming the folder when
/// it is empty, exists as something other than a folder, or cannot be created.
void prepareOutputDirectory(const std::string& dir);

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
