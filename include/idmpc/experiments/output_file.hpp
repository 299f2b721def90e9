#pragma once

// Writing the experiments' output files (log.csv, summary.json, tables.md) so that no write
// error goes unseen (docs/experiments.md, "Output files"): a full disk or /dev/full is an
// idmpc::Error naming the file, never a short file and a run that says it succeeded.

#include <functional>
#include <ostream>
#include <string>

namespace idmpc::experiments {

/// Opens `path` for writing (truncating it), lets `write` fill the stream, then flushes and
/// closes it. Throws idmpc::Error "<who>: cannot write '<path>': <reason>" when the file
/// cannot be opened or any write, the flush or the close fails (`who` is the command or
/// experiment, "swingup"; an empty `who` leaves the prefix out).
void writeOutputFile(const std::string& who, const std::string& path,
                     const std::function<void(std::ostream&)>& write);

}  // namespace idmpc::experiments
