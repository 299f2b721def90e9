#pragma once

#include <string>
#include <vector>

namespace idmpc::apps {

/// How a child process ended. `started` is false when it could not be started at all; then
/// `error` says why. A child that ran has `exit_code` (or `signal` when a signal ended it).
struct ProcessResult {
  bool started = false;
  int exit_code = -1;
  int signal = 0;
  std::string error;

  bool succeeded() const { return started && signal == 0 && exit_code == 0; }
  /// "exited with status 1", "was killed by signal 9" or the reason it did not start.
  std::string describe() const;
};

/// Runs `argv[0]` (an absolute path to an executable) with the arguments `argv[1..]`, each
/// passed as one argument exactly as given, and waits for it. No shell is involved: nothing in
/// an argument is ever interpreted (quotes, `;`, `$()`, backticks, spaces, newlines), and the
/// program is not looked up in PATH. The child inherits the environment, stdout and stderr.
ProcessResult runProcess(const std::vector<std::string>& argv);

}  // namespace idmpc::apps
