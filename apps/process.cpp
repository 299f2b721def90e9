#include "process.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

extern char** environ;

namespace idmpc::apps {

std::string ProcessResult::describe() const {
  if (!started) return error;
  if (signal != 0) return "was killed by signal " + std::to_string(signal);
  return "exited with status " + std::to_string(exit_code);
}

ProcessResult runProcess(const std::vector<std::string>& argv) {
  ProcessResult result;
  if (argv.empty() || argv[0].empty() || argv[0][0] != '/') {
    result.error = "the program to run must be given by an absolute path";
    return result;
  }
  if (::access(argv[0].c_str(), X_OK) != 0) {
    result.error = "'" + argv[0] + "' is not an executable file (" + std::strerror(errno) + ")";
    return result;
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  pid_t pid = 0;
  // posix_spawn takes the path as given: no PATH search (its p variant would search).
  const int rc = ::posix_spawn(&pid, argv[0].c_str(), nullptr, nullptr, args.data(), environ);
  if (rc != 0) {
    result.error = "cannot start '" + argv[0] + "' (" + std::strerror(rc) + ")";
    return result;
  }
  result.started = true;
  int status = 0;
  pid_t waited = 0;
  do {
    waited = ::waitpid(pid, &status, 0);
  } while (waited < 0 && errno == EINTR);
  if (waited < 0) {
    result.error = std::string("cannot wait for the child process (") + std::strerror(errno) + ")";
    result.started = false;
    return result;
  }
  if (WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.signal = WTERMSIG(status);
  }
  return result;
}

}  // namespace idmpc::apps
