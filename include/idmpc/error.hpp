#pragma once

#include <cstddef>

#include <sstream>
#include <stdexcept>
#include <string>

namespace idmpc {

/// The one exception type of idmpc: thrown for errors a caller can cause (bad model files,
/// wrong sizes, unknown names, non-finite inputs, invalid options). The message names the
/// offending element and its value. Numerical failures inside a control loop are statuses,
/// never exceptions.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

namespace detail {
inline void appendAll(std::ostringstream&) {}
template <typename T, typename... Rest>
void appendAll(std::ostringstream& os, const T& first, const Rest&... rest) {
  os << first;
  appendAll(os, rest...);
}
}  // namespace detail

/// Builds a message from its pieces and throws idmpc::Error.
template <typename... Args>
[[noreturn]] void fail(const Args&... args) {
  std::ostringstream os;
  detail::appendAll(os, args...);
  throw Error(os.str());
}

/// The name of an enumerator whose values run 0 .. N-1, from a list in that order ("?" for a
/// value outside it): enumName(kind, {"revolute", "prismatic", "free-flyer"}).
template <class Enum, size_t N>
const char* enumName(Enum value, const char* const (&names)[N]) {
  const auto k = static_cast<size_t>(value);
  return k < N ? names[k] : "?";
}

}  // namespace idmpc
