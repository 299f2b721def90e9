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
  if (run.err.find("built without OSMesa") != std::string::npos) GTEST_SKIP() << run.err;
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
      {{"swingup", "--formulation", "ipopt", "--torque-limit", "20"}, "no inequality terms"},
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
      {{"swingup", "--formulation", "ipopt", "--ipopt-transcription", "double"},
       "unknown Ipopt transcription 'double'"},
      // The Ipopt run's settings, which used to be checked after the ID and FD runs wrote.
      {{"main", "--duration", "0.005", "--ipopt-duration", "0"}, "duration"},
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
