// Output folders whose names are shell syntax produce exactly that folder and run nothing
// else (the plots are drawn through an argument vector, never a shell); a missing plotting
// interpreter leaves the data files written and the run successful.

#include <spawn.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs the idmpc binary in `cwd` with `args`, plus `extra_env` ("NAME=value") on top of this
/// process's environment; stderr goes to a file that is returned.
CliRun runIdmpc(const fs::path& cwd, const std::vector<std::string>& args,
             const std::vector<std::string>& extra_env = {}) {
  std::vector<std::string> argv = {IDMPC_CLI_PATH};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (std::string& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) env.emplace_back(*e);
  env.insert(env.end(), extra_env.begin(), extra_env.end());
  std::vector<char*> cenv;
  for (std::string& e : env) cenv.push_back(e.data());
  cenv.push_back(nullptr);

  const fs::path err_file = cwd.parent_path() / (cwd.filename().string() + ".stderr");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  pid_t pid = 0;
  CliRun run;
  const int rc = posix_spawn(&pid, cargv[0], &actions, nullptr, cargv.data(), cenv.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return run;
  int status = 0;
  waitpid(pid, &status, 0);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.err = slurp(err_file);
  return run;
}

/// A fresh, empty working folder for one test, unique to this process (two builds' suites may
/// run at once on one machine).
fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("idmpc_out_paths_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

nlohmann::json summary(const fs::path& folder) {
  return nlohmann::json::parse(slurp(folder / "summary.json"));
}

// Each name would run `touch pwned` (creating the marker in the working folder) if it reached
// a shell, whatever the quoting around it.
const std::vector<std::string> kHostileNames = {
    "q'uote';touch pwned;'",
    "d\"ouble\";touch pwned;\"",
    "semi;touch pwned",
    "sub$(touch pwned)",
    "back`touch pwned`tick",
    "with space & touch pwned",
    "new\nline\ntouch pwned",
    "-leading dash",
    "--out",
    "nested/x';touch pwned;'",
    "$HOME|touch pwned>x",
};

class HostileOutputFolder : public ::testing::TestWithParam<int> {};

TEST_P(HostileOutputFolder, ProducesExactlyThatFolderAndRunsNothingElse) {
  const std::string name = kHostileNames[static_cast<size_t>(GetParam())];
  const fs::path cwd = freshDir("hostile" + std::to_string(GetParam()));
  const CliRun run = runIdmpc(cwd, {"swingup", "--duration", "0.005", "--out=" + name});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const fs::path folder = cwd / name;
  ASSERT_TRUE(fs::is_directory(folder)) << "no folder named exactly '" << name << "'";
  EXPECT_TRUE(fs::is_regular_file(folder / "log.csv"));
  ASSERT_TRUE(fs::is_regular_file(folder / "summary.json"));
  // The plot ran with that folder in its arguments and wrote into it.
  const nlohmann::json figures = summary(folder)["figures"];
  ASSERT_EQ(figures.size(), 1u);
  EXPECT_TRUE(figures[0]["written"].get<bool>()) << figures.dump() << "\n" << run.err;
  EXPECT_TRUE(fs::is_regular_file(folder / "swingup.png"));
  EXPECT_FALSE(fs::exists(cwd / "pwned")) << "a payload ran";
  EXPECT_FALSE(fs::exists(cwd / "x")) << "a payload ran";
  // Nothing but the one top-level entry the name begins with.
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(cwd)) entries.push_back(e.path().filename().string());
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0], fs::path(name).begin()->string());
}

INSTANTIATE_TEST_SUITE_P(Names, HostileOutputFolder,
                         ::testing::Range(0, static_cast<int>(kHostileNames.size())));

TEST(OutputFolder, RefusedByTheFilesystemIsAClearError) {
  const fs::path cwd = freshDir("refused");
  const std::string too_long(300, 'a');  // NAME_MAX is 255
  CliRun run = runIdmpc(cwd, {"swingup", "--duration", "0.005", "--out", too_long + ";touch pwned"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("idmpc: error: cannot create the output folder"), std::string::npos)
      << run.err;
  std::ofstream(cwd / "file").put('x');
  run = runIdmpc(cwd, {"swingup", "--duration", "0.005", "--out", "file"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("exists and is not a folder"), std::string::npos) << run.err;
  run = runIdmpc(cwd, {"swingup", "--duration", "0.005", "--out="});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("idmpc: error:"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(cwd / "pwned"));
}

TEST(OutputFolder, MissingInterpreterKeepsTheDataAndTheRun) {
  const fs::path cwd = freshDir("nopython");
  for (const std::string& python : {std::string("/nonexistent/python3"), std::string("python3")}) {
    const CliRun run = runIdmpc(cwd, {"swingup", "--duration", "0.005", "--out", "run"},
                             {"IDMPC_PYTHON=" + python});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.err.find("idmpc: error: cannot draw swingup.png"), std::string::npos) << run.err;
    EXPECT_TRUE(fs::is_regular_file(cwd / "run" / "log.csv"));
    EXPECT_FALSE(fs::exists(cwd / "run" / "swingup.png"));
    const nlohmann::json j = summary(cwd / "run");
    ASSERT_EQ(j["figures"].size(), 1u);
    EXPECT_FALSE(j["figures"][0]["written"].get<bool>());
    EXPECT_NE(j["figures"][0]["reason"].get<std::string>().find(python), std::string::npos);
    EXPECT_TRUE(j.contains("success"));
  }
}

TEST(OutputFolder, FailingPlotScriptIsReportedNotFatal) {
  // An interpreter that exits with status 1 stands for a Python without matplotlib.
  const fs::path cwd = freshDir("badplot");
  const CliRun run = runIdmpc(cwd, {"swingup", "--duration", "0.005", "--out", "run"},
                           {"IDMPC_PYTHON=/bin/false"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("exited with status 1"), std::string::npos) << run.err;
  const nlohmann::json j = summary(cwd / "run");
  EXPECT_FALSE(j["figures"][0]["written"].get<bool>());
}

}  // namespace

namespace {

// One option table for the command line and YAML: a file sets what the command line does not
// give, the command line wins, and a bad file is a clear error.
TEST(Config, YamlSetsOptionsAndTheCommandLineWins) {
  const fs::path cwd = freshDir("config");
  std::ofstream(cwd / "run.yaml") << "duration: 0.005\nkmax: 4\nN: 12\nout: from_yaml\n";
  CliRun run = runIdmpc(cwd, {"swingup", "--config", "run.yaml", "--N", "15"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = summary(cwd / "from_yaml");
  EXPECT_EQ(j["settings"]["kmax"].get<int>(), 4);
  EXPECT_EQ(j["settings"]["N"].get<int>(), 15);
  EXPECT_DOUBLE_EQ(j["settings"]["duration"].get<double>(), 0.005);

  std::ofstream(cwd / "bad_key.yaml") << "kmaxx: 4\n";
  run = runIdmpc(cwd, {"swingup", "--config", "bad_key.yaml"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("unknown key 'kmaxx'"), std::string::npos) << run.err;
  std::ofstream(cwd / "bad_type.yaml") << "kmax: many\n";
  run = runIdmpc(cwd, {"swingup", "--config", "bad_type.yaml"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("key 'kmax'"), std::string::npos) << run.err;
  run = runIdmpc(cwd, {"sweep", "--config", "missing.yaml"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("cannot read config 'missing.yaml'"), std::string::npos) << run.err;
}


// The twist's perturbation options reach the run and its summary.
TEST(Config, TwistPerturbationOptionsAreRecorded) {
  const fs::path cwd = freshDir("twistperturb");
  const CliRun run = runIdmpc(cwd, {"twist", "--duration", "0.02", "--noise", "0.002,0.001,0.01",
                                    "--noise-seed", "5", "--delay", "2", "--mass-scale", "1.1",
                                    "--push", "25", "--push-time", "0.01", "--threads", "1",
                                    "--no-plot", "--no-render", "--out", "p"});
  if (run.err.find("needs MuJoCo") != std::string::npos) GTEST_SKIP() << "built without MuJoCo";
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json p = summary(cwd / "p")["perturbations"];
  EXPECT_DOUBLE_EQ(p["noise_angle_rad"].get<double>(), 0.002);
  EXPECT_DOUBLE_EQ(p["noise_position_m"].get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(p["noise_velocity"].get<double>(), 0.01);
  EXPECT_EQ(p["noise_seed"].get<int>(), 5);
  EXPECT_EQ(p["delay_periods"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(p["mass_scale"].get<double>(), 1.1);
  EXPECT_DOUBLE_EQ(p["push_force_n"].get<double>(), 25.0);
}

// The swing-up's perturbation options reach the plant (the run differs from the plain one)
// and its summary.
TEST(Config, SwingUpPerturbationOptionsAreRecordedAndAct) {
  const fs::path cwd = freshDir("swingupperturb");
  CliRun run = runIdmpc(cwd, {"swingup", "--duration", "0.05", "--no-plot", "--out", "plain"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = runIdmpc(cwd, {"swingup", "--duration", "0.05", "--mass-scale", "1.3", "--push", "40",
                       "--push-time", "0.01", "--no-plot", "--out", "p"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json p = summary(cwd / "p")["perturbations"];
  EXPECT_DOUBLE_EQ(p["tip_mass_scale"].get<double>(), 1.3);
  EXPECT_DOUBLE_EQ(p["push_force_n"].get<double>(), 40.0);
  EXPECT_DOUBLE_EQ(p["push_time_s"].get<double>(), 0.01);
  const std::string plain = slurp(cwd / "plain" / "log.csv"), pushed = slurp(cwd / "p" / "log.csv");
  EXPECT_NE(plain.find("residual_norm_before_update"), std::string::npos);
  EXPECT_NE(plain, pushed);
}

// --video (docs/video.md): OUT/video.mp4 at real-time speed, noted in summary.json with its
// frame count; skipped in a build without OSMesa or without Debian's ffmpeg.
bool videoUnavailable(const CliRun& run) {
  return run.err.find("built without OSMesa") != std::string::npos ||
         run.err.find("built without it") != std::string::npos ||  // without MuJoCo
         run.err.find("is not an executable file") != std::string::npos;
}

TEST(Video, SwingUpAndTwistWriteVideoAndRecordIt) {
  const fs::path cwd = freshDir("video");
  // 0.1 s at 1 kHz, a frame every 20 periods: 5 frames.
  CliRun run = runIdmpc(cwd, {"swingup", "--duration", "0.1", "--no-plot", "--video", "--out", "s 'v;x'"});
  if (videoUnavailable(run)) GTEST_SKIP() << run.err;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(fs::is_regular_file(cwd / "s 'v;x'" / "video.mp4"));
  nlohmann::json v = summary(cwd / "s 'v;x'")["video"];
  EXPECT_EQ(v["frames"].get<int>(), 5) << v;
  EXPECT_EQ(v["frame_rate"].get<std::string>(), "50/1");
  EXPECT_EQ(v["path"].get<std::string>(), "s 'v;x'/video.mp4");
  EXPECT_TRUE(v["error"].is_null());
  EXPECT_NE(run.err.find("swingup: video"), std::string::npos) << run.err;
  // 0.05 s at 400 Hz, a frame every 8 periods: periods 0, 8, 16.
  run = runIdmpc(cwd, {"twist", "--duration", "0.05", "--threads", "1", "--no-plot", "--no-render", "--video",
                       "--out", "t"});
  if (run.err.find("needs MuJoCo") != std::string::npos) GTEST_SKIP() << "built without MuJoCo";
  ASSERT_EQ(run.exit_code, 0) << run.err;
  v = summary(cwd / "t")["video"];
  EXPECT_EQ(v["frames"].get<int>(), 3) << v;
  EXPECT_TRUE(fs::is_regular_file(cwd / "t" / "video.mp4"));
  // No --video: null.
  run = runIdmpc(cwd, {"swingup", "--duration", "0.01", "--no-plot", "--out", "n"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(summary(cwd / "n")["video"].is_null());
}

// A missing ffmpeg is an error naming it, before the run: no log is written.
TEST(Video, MissingFfmpegStopsTheRunBeforeItStarts) {
  const fs::path cwd = freshDir("videonoffmpeg");
  const CliRun run = runIdmpc(cwd, {"swingup", "--duration", "0.1", "--no-plot", "--video", "--out", "r"},
                              {"IDMPC_FFMPEG=/nonexistent"});
  if (run.err.find("built without OSMesa") != std::string::npos ||
      run.err.find("built without it") != std::string::npos) {
    GTEST_SKIP() << run.err;  // no OSMesa, or no MuJoCo
  }
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("idmpc: error: video: ffmpeg '/nonexistent' is not an executable file"), std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(cwd / "r" / "log.csv"));
}

}  // namespace

namespace {

// Every numeric option is checked before anything runs or is written: each of these command
// lines ends with `idmpc: error:` naming the setting, exit 2, and no output folder.
TEST(BadOptions, EveryBadNumberIsRefusedBeforeTheRun) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"swingup", "--duration", "0"}, "duration"},
      {{"swingup", "--duration", "-1"}, "duration"},
      {{"swingup", "--duration", "nan"}, "duration"},
      {{"swingup", "--duration", "inf"}, "duration"},
      {{"swingup", "--dt", "1e-12"}, "control periods"},
      {{"swingup", "--dt", "1e9"}, "sampling period"},
      {{"swingup", "--h", "inf"}, "h (the forward-difference step)"},
      {{"swingup", "--Tf", "inf"}, "Tf"},
      {{"swingup", "--alpha", "inf"}, "alpha"},
      {{"swingup", "--zeta", "inf"}, "zeta"},
      {{"swingup", "--Qq", "inf"}, "Qq"},
      {{"swingup", "--N", "0"}, "N"},
      {{"swingup", "--N", "1.5"}, "--N"},
      {{"swingup", "--kmax", "-3"}, "kmax"},
      {{"twist", "--threads", "-5"}, "threads"},
      {{"twist", "--duration", "inf"}, "duration"},
      {{"twist", "--sim-dt", "0.01"}, "MuJoCo time step"},
      {{"sweep", "--joints", "4", "--passive", "9"}, "nP = 9"},
      {{"sweep", "--joints", "4", "--passive", "-1"}, "nP value"},
      {{"sweep", "--duration", "0"}, "duration"},
      {{"main", "--out", ""}, "must not be empty"},
      {{"swingup", "--no-such-option", "1"}, "--no-such-option"},
      {{"twist", "--noise", "0.001,0.001"}, "--noise must be three numbers"},
      {{"twist", "--noise", "a,b,c"}, "--noise must be three numbers"},
      {{"twist", "--noise", "1,2,3,4"}, "--noise must be three numbers"},
      {{"twist", "--noise", "-1,0,0"}, "angle noise"},
      {{"twist", "--noise", "0,0,nan"}, "velocity noise"},
      {{"twist", "--delay", "-1"}, "measurement delay"},
      {{"twist", "--mass-scale", "0"}, "mass scale"},
      {{"twist", "--push", "inf"}, "push force"},
      {{"twist", "--terminal-ramp", "-0.1"}, "terminal ramp"},
      {{"swingup", "--N"}, "--N"},
      {{"swingup", "--N", "10", "--N", "12"}, "--N"},
      {{"swingup", "--out", "/dev/null"}, "/dev/null"},
      {{"swingup", "--out", "/proc/idmpc"}, "/proc/idmpc"},
      {{"swingup", "--mass-scale", "0"}, "mass scale"},
      {{"swingup", "--push", "nan"}, "push force"},
      {{"swingup", "--torque-limit", "-5"}, "torque limit"},
      {{"swingup", "--solver", "ipopt", "--torque-limit", "20"}, "no inequality terms"},
      {{"twist", "--solver", "ipopt"}, "not available for the twist"},
      {{"sweep", "--solver", "ipopt"}, "cgmres, newton or both"},
      {{"twist", "--solver", "newton", "--inequalities", "--mu", "0"}, "friction coefficient"},
      {{"twist", "--push-duration", "-1"}, "push duration"},
      {{"swingup", "--video", "--video-fps", "0"}, "video's frame rate"},
      {{"twist", "--video-fps", "nan"}, "video's frame rate"},
      {{"walk", "--vx", "2"}, "forward velocity (--vx)"},
      {{"walk", "--solver", "cgmres"}, "Newton solver only"},
      {{"walk", "--duty", "1.5"}, "duty factor"},
      {{"walk", "--sim-dt", "0.01"}, "MuJoCo time step"},
      // Checked inside the experiment, which used to run after the folder was made.
      {{"swingup", "--plant", "raisim"}, "unknown plant 'raisim'"},
      // The formulation and the solver are two choices (issue 30): ipopt is a solver.
      {{"swingup", "--formulation", "ipopt"}, "'ipopt' is a solver, not a formulation: use --solver ipopt"},
      {{"swingup", "--solver", "ipopts"}, "unknown solver 'ipopts' (use cgmres, newton or ipopt)"},
      // The Ipopt run's settings, which used to be checked after the ID and FD runs wrote.
      // Issue 32, item 18: the message names the option.
      {{"main", "--duration", "0.005", "--ipopt-duration", "0"}, "(--ipopt-duration)"},
      // Issue 32, item 3: a run shorter than one control period makes no update, and used
      // to report its summary (twist and walk: success true).
      {{"twist", "--duration", "1e-9"}, "(--duration) 1e-09 s is shorter than one control period"},
      {{"walk", "--duration", "0.001"},
       "(--dt) is 0.0025 s, so the run would make no control update"},
      {{"swingup", "--duration", "1e-9"}, "shorter than one control period"},
      {{"sweep", "--duration", "1e-9"}, "shorter than one control period"},
      {{"main", "--duration", "1e-9"},
       "the C/GMRES runs' duration (--duration) 1e-09 s is shorter"},
      // Issue 32, item 4: an empty value used to run as 0.
      {{"walk", "--vx", ""}, "--vx: must not be empty"},
      {{"swingup", "--Qv", ""}, "--Qv: must not be empty"},
      {{"main", "--ipopt-duration", ""}, "--ipopt-duration: must not be empty"},
      // Issue 32, item 8: integers are decimal (010 was read as octal 8).
      {{"swingup", "--N", "010"}, "--N: must be a decimal integer"},
      // Issue 32, item 5: a sweep with no cell used to write empty tables and exit 0.
      {{"sweep", "--joints", "4", "--passive", "1"}, "sweep: no cell to run"},
      // Issue 32, item 17: the walk's velocity floors.
      {{"walk", "--velocity-floor", "0"}, "velocity floor (--velocity-floor)"},
      {{"walk", "--yaw-rate-floor", "nan"}, "yaw rate floor (--yaw-rate-floor)"},
      // Issue 32, item 18: a misspelt command.
      {{"frobnicate"},
       "unknown command 'frobnicate' (the commands: info, swingup, sweep, twist, walk, main)"},
  };
  const fs::path cwd = freshDir("badoptions");
  for (const auto& [args, piece] : cases) {
    std::vector<std::string> argv = args;
    if (std::find(args.begin(), args.end(), "--out") == args.end()) argv.push_back("--out=run");
    const CliRun run = runIdmpc(cwd, argv);
    std::string line;
    for (const std::string& a : args) line += a + " ";
    if (run.err.find("needs MuJoCo") != std::string::npos) continue;  // a build without it
    EXPECT_EQ(run.exit_code, 2) << line << "\n" << run.err;
    EXPECT_NE(run.err.find("idmpc: error:"), std::string::npos) << line << "\n" << run.err;
    EXPECT_NE(run.err.find(piece), std::string::npos) << line << "\n" << run.err;
    EXPECT_FALSE(fs::exists(cwd / "run")) << line << ": an output folder was written";
  }
}

}  // namespace

namespace {

// Issue 32, item 5: YAML `passive: []` ran no cell and exited 0; item 8: `N: 010` was octal.
TEST(Config, EmptyListsAndLeadingZerosAreRefused) {
  const fs::path cwd = freshDir("configrefused");
  std::ofstream(cwd / "empty.yaml") << "passive: []\nduration: 0.002\nout: run\n";
  CliRun run = runIdmpc(cwd, {"sweep", "--config", "empty.yaml", "--no-plot"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("idmpc: error: sweep: no nP values (--passive)"), std::string::npos)
      << run.err;
  std::ofstream(cwd / "octal.yaml") << "N: 010\nduration: 0.002\nout: run\n";
  run = runIdmpc(cwd, {"swingup", "--config", "octal.yaml", "--no-plot"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("key 'N' must be an integer, got '010'"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(cwd / "run"));
}

// Issue 32, item 18: no command, or an unknown one, lists the commands.
TEST(Commands, MissingOrUnknownCommandListsThem) {
  const fs::path cwd = freshDir("commands");
  CliRun run = runIdmpc(cwd, {});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("idmpc: error: no command given (the commands: info, swingup"),
            std::string::npos)
      << run.err;
  run = runIdmpc(cwd, {"swingupp", "--duration", "0.005"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("idmpc: error: unknown command 'swingupp'"), std::string::npos) << run.err;
}

// Issue 32, item 6: every output file is flushed and checked. Each file of each command is
// sent to /dev/full (a symbolic link in the output folder): the run fails with an error that
// names the file, where it used to exit 0 (or report a JSON parse error for summary.json).
TEST(WriteErrors, EveryFileNamesItselfWhenItCannotBeWritten) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::vector<std::string> sweep = {"sweep",     "--duration", "0.002", "--joints",
                                          "4",         "--passive",  "0",     "--no-plot"};
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"swingup", "--duration", "0.005", "--no-plot"}, "log.csv"},
      {{"swingup", "--duration", "0.005", "--no-plot"}, "summary.json"},
      {sweep, "tables.md"},
      {sweep, "summary.json"},
      {{"twist", "--duration", "0.005", "--threads", "1", "--no-plot", "--no-render"}, "log.csv"},
      {{"walk", "--duration", "0.005", "--threads", "1", "--no-plot"}, "summary.json"},
  };
  const fs::path cwd = freshDir("writeerrors");
  int k = 0;
  for (const auto& [args, file] : cases) {
    const std::string out = "run" + std::to_string(k++);
    fs::create_directories(cwd / out);
    fs::create_symlink("/dev/full", cwd / out / file);
    std::vector<std::string> argv = args;
    argv.push_back("--out=" + out);
    const CliRun run = runIdmpc(cwd, argv);
    if (run.err.find("needs MuJoCo") != std::string::npos) continue;  // a build without it
    const std::string line = args[0] + " " + file;
    EXPECT_EQ(run.exit_code, 2) << line << "\n" << run.err;
    EXPECT_NE(run.err.find("idmpc: error: " + args[0] + ": cannot write '" + out + "/" + file +
                           "': No space left on device"),
              std::string::npos)
        << line << "\n" << run.err;
  }
}

// Issue 32, item 7: a run that fails before it writes anything (here the model is missing)
// removes the folders it created; a folder that was there before stays.
TEST(OutputFolder, FailedRunLeavesNoEmptyFolder) {
  const fs::path cwd = freshDir("failedrun");
  const std::vector<std::string> no_models = {"IDMPC_MODEL_DIR=/nonexistent"};
  fs::create_directories(cwd / "existing");
  const std::vector<std::vector<std::string>> cases = {
      {"swingup", "--plant", "mujoco", "--duration", "0.005", "--no-plot", "--out", "a/b/c"},
      {"swingup", "--plant", "mujoco", "--duration", "0.005", "--no-plot", "--out", "existing"},
      {"twist", "--duration", "0.005", "--no-plot", "--no-render", "--out", "t"},
      {"walk", "--duration", "0.005", "--no-plot", "--out", "w"},
  };
  for (const std::vector<std::string>& args : cases) {
    const CliRun run = runIdmpc(cwd, args, no_models);
    if (run.err.find("needs MuJoCo") != std::string::npos) continue;  // a build without it
    EXPECT_EQ(run.exit_code, 2) << args[0] << "\n" << run.err;
    EXPECT_NE(run.err.find("idmpc: error:"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("/nonexistent/"), std::string::npos) << run.err;
  }
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(cwd)) entries.push_back(e.path().filename().string());
  EXPECT_EQ(entries, std::vector<std::string>{"existing"});
}

// Issue 32, item 17: the walk's velocity bar has an absolute floor. A command of 1e-320 m/s
// failed (its relative error was infinite); a zero command checks the forward speed too.
TEST(WalkCommand, VelocityBarHasAnAbsoluteFloor) {
  const fs::path cwd = freshDir("walkfloor");
  CliRun run = runIdmpc(cwd, {"walk", "--vx", "1e-320", "--duration", "0.01", "--threads", "1",
                              "--no-plot", "--out", "tiny"});
  if (run.err.find("needs MuJoCo") != std::string::npos) GTEST_SKIP() << "built without MuJoCo";
  ASSERT_EQ(run.exit_code, 0) << run.err;
  nlohmann::json j = summary(cwd / "tiny");
  EXPECT_TRUE(j["success"].get<bool>()) << j.dump(2);
  EXPECT_LE(j["vx_error"].get<double>(), 0.02);
  // The same standing robot against a floor below its residual motion (a few um/s) fails.
  run = runIdmpc(cwd, {"walk", "--vx", "0", "--velocity-floor", "1e-9", "--duration", "0.01",
                       "--threads", "1", "--no-plot", "--out", "zero"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  j = summary(cwd / "zero");
  EXPECT_FALSE(j["success"].get<bool>()) << j.dump(2);
  EXPECT_GT(j["vx_error"].get<double>(), 1e-9);
}

}  // namespace
