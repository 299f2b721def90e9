// The program's last line of defence (apps/guard.hpp): every exception becomes one message and
// an exit code, 2 for bad input and 1 for a bug inside idmpc; nothing escapes main.

#include <filesystem>
#include <functional>
#include <new>
#include <sstream>
#include <streambuf>
#include <stdexcept>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

#include "guard.hpp"
#include "idmpc/error.hpp"

namespace idmpc::apps {
namespace {

struct GuardCase {
  const char* name;
  std::function<int()> body;
  int exit_code;
  const char* message;  // the first line of stderr starts with it
};

TEST(RunGuarded, EveryExceptionBecomesOneMessageAndAnExitCode) {
  const GuardCase cases[] = {
      {"success", [] { return 0; }, 0, ""},
      {"a command's own code", [] { return 3; }, 3, ""},
      {"bad input", []() -> int { throw Error("key 'N' must be an integer, got '1.5'"); }, 2,
       "idmpc: error: key 'N' must be an integer, got '1.5'"},
      {"file system",
       []() -> int {
         throw std::filesystem::filesystem_error(
             "cannot create directory", std::filesystem::path("/proc/x"),
             std::make_error_code(std::errc::permission_denied));
       },
       2, "idmpc: error: "},
      {"out of memory", []() -> int { throw std::bad_alloc(); }, 2, "idmpc: error: out of memory"},
      {"a bug: std::exception", []() -> int { throw std::logic_error("vector::_M_range_check"); },
       1, "idmpc: internal error: vector::_M_range_check"},
      {"a bug: std::length_error", []() -> int { throw std::length_error("vector::reserve"); }, 1,
       "idmpc: internal error: vector::reserve"},
      {"a bug: not an exception", []() -> int { throw 42; }, 1,
       "idmpc: internal error: an exception of unknown type"},
  };
  for (const GuardCase& c : cases) {
    std::ostringstream err;
    EXPECT_EQ(runGuarded(err, c.body), c.exit_code) << c.name;
    const std::string text = err.str();
    EXPECT_EQ(text.rfind(c.message, 0), 0u) << c.name << ": " << text;
    if (c.exit_code == 0 || c.exit_code == 3) {
      EXPECT_TRUE(text.empty()) << c.name << ": " << text;
    } else if (c.exit_code == 1) {
      EXPECT_NE(text.find("This is a bug in idmpc"), std::string::npos) << c.name << ": " << text;
    } else {
      EXPECT_EQ(text.find('\n'), text.size() - 1) << c.name << ": one line, got " << text;
    }
  }
}

TEST(RunGuarded, AStreamThatCannotBeWrittenStillGivesTheExitCode) {
  struct RefusingBuffer : std::streambuf {
    int_type overflow(int_type) override { return traits_type::eof(); }  // every write fails
  } refusing;
  std::ostream closed(&refusing);
  closed.exceptions(std::ios::badbit);  // and a failed write throws
  EXPECT_EQ(runGuarded(closed, []() -> int { throw Error("bad"); }), 2);
  EXPECT_EQ(runGuarded(closed, []() -> int { throw std::runtime_error("bug"); }), 1);
}

}  // namespace
}  // namespace idmpc::apps
