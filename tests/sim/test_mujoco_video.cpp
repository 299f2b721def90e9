// MujocoVideoWriter (docs/video.md): the stride and the exact frame rate, a short video of the
// arm's view checked by ffprobe (frame count, size, rate), and the failures a user can meet:
// bad sizes, a missing ffmpeg, an ffmpeg that exits at once.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "idmpc/error.hpp"
#include "idmpc/rbd/builders.hpp"
#include "idmpc/sim/mujoco_video.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using idmpc::MujocoVideoWriter;
using idmpc::VideoSettings;

// A program's standard output, run from an argument vector (no shell).
std::string captureOutput(const std::vector<std::string>& argv, int* status) {
  int fds[2];
  if (::pipe(fds) != 0) return "";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  std::string out;
  char buf[4096];
  ssize_t n = 0;
  while (rc == 0 && ((n = ::read(fds[0], buf, sizeof(buf))) > 0 || (n < 0 && errno == EINTR))) {
    if (n > 0) out.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  *status = -1;
  if (rc == 0) ::waitpid(pid, status, 0);
  return out;
}

// Sets an environment variable for a scope, restoring it after.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (had_) {
      ::setenv(name_, old_.c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

// The arm's video view (models/arm/arm_view.xml), loaded once per test.
class ArmVideo : public ::testing::Test {
 protected:
  void SetUp() override {
    char error[1000] = "";
    m_ = mj_loadXML((idmpc::modelDirectory() + "/arm/arm_view.xml").c_str(), nullptr, error, sizeof(error));
    ASSERT_NE(m_, nullptr) << error;
    d_ = mj_makeData(m_);
    settings_.width = 160;
    settings_.height = 120;
    settings_.distance = 12.0;
    settings_.elevation = -8.0;
  }
  void TearDown() override {
    if (d_) mj_deleteData(d_);
    if (m_) mj_deleteModel(m_);
  }
  // The arm at time t of a made-up swing.
  void pose(double t) {
    for (int j = 0; j < m_->nq; ++j) d_->qpos[j] = (j == 0 ? M_PI : 0.0) + 0.5 * std::sin(6.0 * t + j);
    mj_kinematics(m_, d_);
    mj_comPos(m_, d_);
    mj_camlight(m_, d_);
  }
  static void skipWithoutOsmesa() {
    if (!idmpc::mujocoVideoBuilt()) GTEST_SKIP() << "idmpc was built without OSMesa: no offscreen rendering";
  }
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  VideoSettings settings_;
};

TEST(MujocoVideo, StrideAndExactFrameRate) {
  EXPECT_EQ(idmpc::videoStride(50.0, 1e-3), 20);    // the swing-up at 1 kHz
  EXPECT_EQ(idmpc::videoStride(50.0, 2.5e-3), 8);   // the twist at 400 Hz
  EXPECT_EQ(idmpc::videoStride(50.0, 0.1), 1);      // slower control than video: every period
  EXPECT_EQ(idmpc::videoStride(30.0, 1e-3), 33);
  EXPECT_EQ(idmpc::videoFrameRate(20, 1e-3).text(), "50/1");
  EXPECT_EQ(idmpc::videoFrameRate(8, 2.5e-3).text(), "50/1");
  EXPECT_EQ(idmpc::videoFrameRate(33, 1e-3).text(), "1000/33");  // not rounded to 30
  EXPECT_EQ(idmpc::videoFrameRate(1, 0.1).text(), "10/1");
  EXPECT_THROW(idmpc::videoStride(0.0, 1e-3), idmpc::Error);
  EXPECT_THROW(idmpc::videoStride(50.0, std::nan("")), idmpc::Error);
  EXPECT_THROW(idmpc::videoFrameRate(0, 1e-3), idmpc::Error);
}

TEST_F(ArmVideo, RefusesOddOrEmptySizes) {
  const std::string path = testing::TempDir() + "idmpc_video_bad.mp4";
  for (auto [w, h] : {std::pair{161, 120}, std::pair{160, 0}, std::pair{-2, 120}}) {
    settings_.width = w;
    settings_.height = h;
    try {
      MujocoVideoWriter writer(m_, path, 1e-3, settings_);
      ADD_FAILURE() << w << " x " << h << " was accepted";
    } catch (const idmpc::Error& e) {
      EXPECT_NE(std::string(e.what()).find("even and > 0"), std::string::npos) << e.what();
    }
  }
}

// 0.3 s at 1 kHz and 50 fps: frames at periods 0, 20, ..., 280, so 15 frames of 1/50 s, the
// video as long as the run. The folder's name holds a space, quotes and ';' (no shell).
TEST_F(ArmVideo, ShortVideoHasTheExpectedFramesAndSize) {
  skipWithoutOsmesa();
  const fs::path dir = fs::path(testing::TempDir()) / "idmpc video 'a;b\"c";
  fs::create_directories(dir);
  const std::string path = (dir / "video.mp4").string();
  fs::remove(path);
  const double dt = 1e-3;
  MujocoVideoWriter writer(m_, path, dt, settings_);
  EXPECT_EQ(writer.stride(), 20);
  int rendered = 0;
  for (int k = 0; k < 300; ++k) {
    if (writer.frameDue()) pose(k * dt);
    rendered += writer.period(d_) ? 1 : 0;
  }
  writer.finish();
  EXPECT_EQ(rendered, 15);
  EXPECT_EQ(writer.frames(), 15);
  ASSERT_TRUE(fs::is_regular_file(path));
  EXPECT_GT(fs::file_size(path), 1000u);

  if (::access("/usr/bin/ffprobe", X_OK) != 0) GTEST_SKIP() << "no /usr/bin/ffprobe (Debian's ffmpeg)";
  int status = 0;
  const std::string out = captureOutput({"/usr/bin/ffprobe", "-v", "error", "-count_frames", "-select_streams",
                                         "v:0", "-show_entries", "stream=nb_read_frames,width,height,r_frame_rate",
                                         "-of", "default=noprint_wrappers=1", "file:" + path},
                                        &status);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  // key=value lines, in ffprobe's order whatever the order asked.
  std::map<std::string, std::string> fields;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    const size_t eq = line.find('=');
    if (eq != std::string::npos) fields[line.substr(0, eq)] = line.substr(eq + 1);
  }
  EXPECT_EQ(fields["width"], "160") << out;
  EXPECT_EQ(fields["height"], "120") << out;
  EXPECT_EQ(fields["nb_read_frames"], "15") << out;
  EXPECT_EQ(fields["r_frame_rate"], "50/1") << out;
}

TEST_F(ArmVideo, MissingFfmpegIsAnErrorNamingIt) {
  skipWithoutOsmesa();
  const ScopedEnv env("IDMPC_FFMPEG", "/nonexistent");
  try {
    MujocoVideoWriter writer(m_, testing::TempDir() + "idmpc_video_none.mp4", 1e-3, settings_);
    ADD_FAILURE() << "no error without ffmpeg";
  } catch (const idmpc::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ffmpeg '/nonexistent' is not an executable file"), std::string::npos) << what;
    EXPECT_NE(what.find("IDMPC_FFMPEG"), std::string::npos) << what;
  }
  const ScopedEnv relative("IDMPC_FFMPEG", "ffmpeg");  // no PATH search
  EXPECT_THROW(MujocoVideoWriter(m_, testing::TempDir() + "idmpc_video_none.mp4", 1e-3, settings_), idmpc::Error);
}

// An "ffmpeg" that exits at once: the frames meet a closed pipe (EPIPE, no SIGPIPE killing
// the test) or fill its buffer, and finish() reports the exit status either way.
TEST_F(ArmVideo, FfmpegThatExitsIsReported) {
  skipWithoutOsmesa();
  if (::access("/bin/false", X_OK) != 0) GTEST_SKIP() << "no /bin/false";
  const ScopedEnv env("IDMPC_FFMPEG", "/bin/false");
  MujocoVideoWriter writer(m_, testing::TempDir() + "idmpc_video_false.mp4", 1e-3, settings_);
  ::usleep(100000);  // let it exit, so that most writes find the pipe closed
  for (int k = 0; k < 10; ++k) {
    pose(0.02 * k);
    writer.addFrame(d_);
  }
  try {
    writer.finish();
    ADD_FAILURE() << "an ffmpeg that exits with status 1 was not reported";
  } catch (const idmpc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'/bin/false' exited with status 1"), std::string::npos) << e.what();
  }
  EXPECT_LT(writer.frames(), 10);
  EXPECT_NO_THROW(writer.finish());  // once is enough
}

}  // namespace
