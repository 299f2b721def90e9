#pragma once

// Checks that must run in a process of their own: what happens when a resource runs out (a
// limit set with setrlimit stays in the child) and code that may hang (an alarm ends the
// child, so that a hang fails the test instead of stalling CI until ctest's timeout).

#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <functional>
#include <string>

namespace idmpc::test {

/// Runs check() in a forked child that an alarm of `seconds` ends. check() returns "" when
/// all is well, else what went wrong. Returns "" when the child exited with 0, else what
/// happened: the child's own message, its exit code or the signal that ended it.
inline std::string runInChild(const std::function<std::string()>& check, unsigned seconds) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe() failed";
  std::fflush(nullptr);  // nothing buffered is written twice
  const pid_t pid = fork();
  if (pid < 0) return "fork() failed";
  if (pid == 0) {
    close(fds[0]);
    alarm(seconds);
    std::string message;
    try {
      message = check();
    } catch (const std::exception& e) {
      message = std::string("uncaught exception: ") + e.what();
    } catch (...) {
      message = "uncaught exception of unknown type";
    }
    if (!message.empty() && write(fds[1], message.data(), message.size()) < 0) _exit(3);
    _exit(message.empty() ? 0 : 1);
  }
  close(fds[1]);
  std::string message;
  char buffer[512];
  for (ssize_t got; (got = read(fds[0], buffer, sizeof buffer)) != 0;) {
    if (got > 0) message.append(buffer, static_cast<size_t>(got));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return message + (message.empty() ? "" : "; ") + "the child was ended by signal " +
           std::to_string(sig) +
           (sig == SIGALRM ? " (SIGALRM: it hung for " + std::to_string(seconds) + " s)" : "");
  }
  return message.empty() ? "the child exited with " + std::to_string(WEXITSTATUS(status)) : message;
}

/// The size of this process's address space in bytes (VmSize, /proc/self/statm).
inline double addressSpaceBytes() {
  unsigned long pages = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%lu", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  return static_cast<double>(pages) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

/// Lowers the address-space limit (ulimit -v) to the current size plus `margin` bytes;
/// false when setrlimit refuses.
inline bool limitAddressSpace(double margin) {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0) return false;
  limit.rlim_cur = static_cast<rlim_t>(addressSpaceBytes() + margin);
  return setrlimit(RLIMIT_AS, &limit) == 0;
}

/// Lifts the address-space limit again (up to the hard limit).
inline void liftAddressSpaceLimit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0) return;
  limit.rlim_cur = limit.rlim_max;
  setrlimit(RLIMIT_AS, &limit);
}

/// The threads of this process (the entries of /proc/self/task), -1 if unreadable.
inline int threadCount() {
  DIR* dir = opendir("/proc/self/task");
  if (dir == nullptr) return -1;
  int n = 0;
  while (const dirent* e = readdir(dir)) n += e->d_name[0] != '.';
  closedir(dir);
  return n;
}

}  // namespace idmpc::test
