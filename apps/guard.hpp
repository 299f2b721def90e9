#pragma once

#include <functional>
#include <iosfwd>

namespace idmpc::apps {

/// Runs `body` (the whole program) and turns every exception into one line on `err` and an
/// exit code: 2 for bad input (idmpc::Error, a file system refusal, out of memory:
/// `idmpc: error: ...`), 1 for anything else (`idmpc: internal error: ...`), which means a
/// check inside idmpc is missing, and the message asks for a report. Nothing escapes.
/// Otherwise returns what `body` returns.
int runGuarded(std::ostream& err, const std::function<int()>& body) noexcept;

}  // namespace idmpc::apps
