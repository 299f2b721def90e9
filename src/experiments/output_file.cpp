#include "idmpc/experiments/output_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "idmpc/error.hpp"

namespace idmpc::experiments {

namespace {

// The system's reason for the last failed call, when it left one in errno.
std::string reason(int err) {
  return err != 0 ? std::string(std::strerror(err)) : std::string("the write failed");
}

[[noreturn]] void cannotWrite(const std::string& who, const std::string& path, int err) {
  fail(who.empty() ? "" : who + ": ", "cannot write '", path, "': ", reason(err));
}

}  // namespace

void writeOutputFile(const std::string& who, const std::string& path,
                     const std::function<void(std::ostream&)>& write) {
  std::ofstream out;
  errno = 0;
  out.open(path, std::ios::out | std::ios::trunc);
  if (!out) cannotWrite(who, path, errno);
  errno = 0;
  write(out);
  // The stream buffers: a full disk shows only when the buffer goes out, so flush and close
  // before asking the stream how it went.
  out.flush();
  out.close();
  if (out.fail()) cannotWrite(who, path, errno);
}

}  // namespace idmpc::experiments
