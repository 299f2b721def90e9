// The YAML settings reader of the commands (apps/options.hpp): a config is one document with
// one map of distinct scalar keys to scalar values of the declared types; every other file is
// an idmpc::Error naming the file, the key or the line, and sets nothing.

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idmpc/error.hpp"
#include "options.hpp"

namespace {

struct Fields {
  int N = 10;
  double dt = 0.001;
  bool flag = false;
  std::string out = "out";
  std::vector<double> q0 = {0.0, 0.0};
};

// A command with one option of each type, parsed from `args` (no program name).
struct Command {
  CLI::App app{"test"};
  Fields f;
  idmpc::apps::OptionTable table{&app, "cmd"};
  explicit Command(std::vector<std::string> args = {}) {
    table.add("--N", "N", f.N, "stages");
    table.add("--dt", "sampling_period", f.dt, "period");
    table.add("--flag", "flag", f.flag, "a switch");
    table.add("--out", "out", f.out, "folder");
    table.add("--q0", "q0", f.q0, "angles");
    std::reverse(args.begin(), args.end());  // CLI11 takes them reversed
    app.parse(args);
  }
};

std::string repeat(const std::string& piece, int n) {
  std::string out;
  for (int k = 0; k < n; ++k) out += piece;
  return out;
}

std::string errorOf(const std::string& text) {
  Command c;
  try {
    c.table.applyConfigText(text, "bad.yaml");
  } catch (const idmpc::Error& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigText, GoodFileSetsEveryType) {
  Command c;
  c.table.applyConfigText(
      "N: 12\nsampling_period: 2.5e-3\nflag: true\nout: 'a b'\nq0: [0.5, -1, 2e-3]\n", "ok.yaml");
  EXPECT_EQ(c.f.q0, (std::vector<double>{0.5, -1.0, 2e-3}));
  EXPECT_EQ(c.f.N, 12);
  EXPECT_DOUBLE_EQ(c.f.dt, 2.5e-3);
  EXPECT_TRUE(c.f.flag);
  EXPECT_EQ(c.f.out, "a b");
}

TEST(ConfigText, CommandLineWinsButTheFileIsStillChecked) {
  Command c({"--N", "15"});
  c.table.applyConfigText("N: 12\nsampling_period: 0.01\n", "ok.yaml");
  EXPECT_EQ(c.f.N, 15);
  EXPECT_DOUBLE_EQ(c.f.dt, 0.01);
  Command d({"--N", "15"});
  EXPECT_THROW(d.table.applyConfigText("N: many\n", "bad.yaml"), idmpc::Error);
}

TEST(ConfigText, EmptyFileAndCommentsSetNothing) {
  for (const char* text : {"", "\n", "# only a comment\n", "---\n", "~\n"}) {
    Command c;
    EXPECT_NO_THROW(c.table.applyConfigText(text, "empty.yaml")) << text;
    EXPECT_EQ(c.f.N, 10);
  }
}

// Each bad file and a piece its message must contain.
TEST(ConfigText, EveryBadFileIsAClearError) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"N: [1, 2]\n", "key 'N' must be an integer, got a sequence"},
      {"N: {a: 1}\n", "key 'N' must be an integer, got a map"},
      {"N:\n", "key 'N' must be an integer, got empty"},
      {"N: 1.5\n", "key 'N' must be an integer, got '1.5'"},
      {"N: 1e20\n", "key 'N' must be an integer, got '1e20'"},
      {"N: 12abc\n", "got '12abc'"},
      {"sampling_period: fast\n", "key 'sampling_period' must be a number, got 'fast'"},
      {"flag: maybe\n", "key 'flag' must be true or false, got 'maybe'"},
      {"out: [a]\n", "key 'out' must be a string, got a sequence"},
      {"q0: {a: 1}\n", "key 'q0' must be a list of numbers, got a map"},
      {"q0: [1, [2]]\n", "key 'q0' must be a list of numbers, but an entry is a sequence"},
      {"q0: [1, x]\n", "key 'q0' must be a list of numbers, got '[1, x]'"},
      {"q0: [1" + repeat(", 1", 1000) + "]\n", "has 1001 entries, at most 1000"},
      {"N: 1\nN: 2\n", "line 2: key 'N' is given twice"},
      {"kmaxx: 4\n", "unknown key 'kmaxx' (known keys: N, flag, out, q0, sampling_period)"},
      {"[a, b]: 1\n", "a key must be a name, got a sequence"},
      {"? {a: 1}\n: 2\n", "a key must be a name, got a map"},
      {"- N: 1\n- N: 2\n", "top level is a sequence"},
      {"12\n", "top level is a scalar"},
      {"N: 1\n---\nN: 2\n", "holds 2 YAML documents"},
      // Found by fuzz_config: yaml-cpp's LoadAll never returned on these (issue 15).
      {",-\n", "holds 2 YAML documents"},
      {",N: ~1. -\n", "holds 2 YAML documents"},
      {"N: [1, 2\n", "not valid YAML"},
      {"\t- x: : :\n", "not valid YAML"},
      {"N: " + std::string(5000, '[') + std::string(5000, ']') + "\n", "not valid YAML"},
      {"a: &x [1]\nN: *x\n", "unknown key 'a'"},
      {"N: &x [1]\n", "got a sequence"},
      // Issue 32, item 8: yaml-cpp read 010 as octal 8 and 0x10 as 16; integers are decimal.
      {"N: 010\n", "key 'N' must be an integer, got '010' (decimal, with no leading zero"},
      {"N: -007\n", "got '-007'"},
      {"N: 0x10\n", "got '0x10'"},
      // Issue 32, item 4: an empty value is not a value.
      {"out: ''\n", "key 'out' must not be empty"},
      {"sampling_period: \"\"\n", "key 'sampling_period' must not be empty"},
  };
  for (const auto& [text, piece] : cases) {
    const std::string what = errorOf(text);
    ASSERT_FALSE(what.empty()) << "accepted: " << text.substr(0, 60);
    EXPECT_NE(what.find("config 'bad.yaml'"), std::string::npos) << what;
    EXPECT_NE(what.find(piece), std::string::npos) << text.substr(0, 60) << "\n -> " << what;
  }
}

// Integers are read as decimal, and a leading zero is refused rather than read as octal
// (README, "Option values").
TEST(DecimalInteger, AcceptsDecimalOnly) {
  for (const char* ok : {"0", "12", "-3", "+7", "-0", "2147483647"}) {
    EXPECT_TRUE(idmpc::apps::isDecimalInteger(ok)) << ok;
  }
  for (const char* bad : {"", "+", "-", "010", "00", "-01", "0x10", "1e3", "1.5", " 12", "12 ",
                          "1_0", "0b1"}) {
    EXPECT_FALSE(idmpc::apps::isDecimalInteger(bad)) << bad;
  }
}

// The message CLI11 gives for `args`, "" when they parse.
std::string parseError(const std::vector<std::string>& args) {
  try {
    Command c(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

// Issue 32, items 4 and 8 on the command line: CLI11 alone read '' as 0 and 010 as octal 8.
TEST(CommandLine, EmptyValuesAndNonDecimalIntegersNameTheOption) {
  EXPECT_NE(parseError({"--dt", ""}).find("--dt: must not be empty"), std::string::npos);
  EXPECT_NE(parseError({"--N", ""}).find("--N: must not be empty"), std::string::npos);
  EXPECT_NE(parseError({"--out", ""}).find("--out: must not be empty"), std::string::npos);
  EXPECT_NE(parseError({"--q0", "1", ""}).find("--q0: must not be empty"), std::string::npos);
  EXPECT_NE(parseError({"--N", "010"}).find("--N: must be a decimal integer"), std::string::npos);
  EXPECT_NE(parseError({"--N", "0x10"}).find("got '0x10'"), std::string::npos);
  EXPECT_EQ(parseError({"--N", "-12", "--dt", "0.5"}), "");
  Command c({"--N", "10", "--dt", "0.05"});
  EXPECT_EQ(c.f.N, 10);
  EXPECT_DOUBLE_EQ(c.f.dt, 0.05);
}

TEST(ConfigFile, UnreadableOrOversizedFilesAreRefused) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("idmpc_options_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto errorOfFile = [](const fs::path& p) -> std::string {
    Command c({"--config", p.string()});
    try {
      c.table.applyConfig();
    } catch (const idmpc::Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(errorOfFile(dir / "missing.yaml").find("cannot read config"), std::string::npos);
  EXPECT_NE(errorOfFile(dir).find("cannot read config"), std::string::npos);
  {
    std::ofstream big(dir / "big.yaml");
    for (std::size_t i = 0; i * 15 <= idmpc::apps::OptionTable::kMaxConfigBytes; ++i) {
      big << "# padding line\n";
    }
  }
  EXPECT_NE(errorOfFile(dir / "big.yaml").find("is longer than"), std::string::npos);
  std::ofstream(dir / "ok.yaml") << "N: 7\n";
  Command c({"--config", (dir / "ok.yaml").string()});
  c.table.applyConfig();
  EXPECT_EQ(c.f.N, 7);
  fs::remove_all(dir);
}

}  // namespace
