#include "idmpc/sim/mujoco_video.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <vector>

#include "idmpc/error.hpp"
#include "mujoco_offscreen.hpp"

extern char** environ;

namespace idmpc {

namespace {

constexpr const char* kWho = "video";

// Writes all of buf to fd. SIGPIPE is blocked in this thread for the write, so that an
// ffmpeg that has exited gives EPIPE instead of killing the process; a SIGPIPE left pending
// by it is taken before the mask is restored. Returns "" or why it failed.
std::string writeAll(int fd, const unsigned char* buf, size_t n) {
  sigset_t pipe_only, old;
  sigemptyset(&pipe_only);
  sigaddset(&pipe_only, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_only, &old);
  std::string why;
  while (n > 0) {
    const ssize_t w = ::write(fd, buf, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      why = errno == EPIPE ? std::string("ffmpeg stopped reading its input (it has exited)")
                           : std::string("cannot write to ffmpeg (") + std::strerror(errno) + ")";
      if (errno == EPIPE && !sigismember(&old, SIGPIPE)) {
        const timespec zero = {0, 0};
        while (sigtimedwait(&pipe_only, nullptr, &zero) < 0 && errno == EINTR) {
        }
      }
      break;
    }
    buf += w;
    n -= static_cast<size_t>(w);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return why;
}

}  // namespace

int videoStride(double fps, double sampling_period) {
  if (!(std::isfinite(fps) && fps > 0.0)) fail(kWho, ": the frame rate must be finite and > 0, got ", fps);
  if (!(std::isfinite(sampling_period) && sampling_period > 0.0)) {
    fail(kWho, ": the sampling period must be finite and > 0, got ", sampling_period);
  }
  const double periods = std::round(1.0 / (fps * sampling_period));
  return periods < 1.0 ? 1 : periods > 1e9 ? 1000000000 : static_cast<int>(periods);
}

FrameRate videoFrameRate(int stride, double sampling_period) {
  if (stride < 1) fail(kWho, ": the stride must be >= 1, got ", stride);
  const double ns = std::round(stride * sampling_period * 1e9);
  if (!(ns >= 1.0 && ns < 9e18)) {
    fail(kWho, ": a frame of ", stride, " periods of ", sampling_period, " s is not a whole number >= 1 of ns");
  }
  FrameRate r{1000000000LL, static_cast<long long>(ns)};
  const long long g = std::gcd(r.num, r.den);
  r.num /= g;
  r.den /= g;
  return r;
}

std::string ffmpegPath() {
  const char* env = std::getenv("IDMPC_FFMPEG");
  return env != nullptr && env[0] != '\0' ? std::string(env) : std::string("/usr/bin/ffmpeg");
}

bool mujocoVideoBuilt() { return detail::offscreenRenderingBuilt(); }

struct MujocoVideoWriter::Impl {
  std::unique_ptr<detail::OffscreenRenderer> renderer;
  detail::FreeCamera camera;
  std::vector<unsigned char> rgb;
  int fd = -1;      // the write end of ffmpeg's stdin
  pid_t pid = -1;   // ffmpeg, until reaped
  std::string ffmpeg;
  std::string error;  // the first failure

  // Closes the pipe (ffmpeg then sees the end of its input and finishes the file) and reaps
  // ffmpeg. Returns "" or how it failed.
  std::string close() {
    if (fd >= 0) ::close(fd);
    fd = -1;
    if (pid < 0) return "";
    int status = 0;
    pid_t waited = 0;
    do {
      waited = ::waitpid(pid, &status, 0);
    } while (waited < 0 && errno == EINTR);
    pid = -1;
    if (waited < 0) return std::string("cannot wait for ffmpeg (") + std::strerror(errno) + ")";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
    if (WIFSIGNALED(status)) return "'" + ffmpeg + "' was killed by signal " + std::to_string(WTERMSIG(status));
    return "'" + ffmpeg + "' exited with status " + std::to_string(WEXITSTATUS(status)) +
           " (its messages are on stderr)";
  }
  ~Impl() { close(); }
};

MujocoVideoWriter::MujocoVideoWriter(const mjModel_* m, const std::string& path, double sampling_period,
                                     const VideoSettings& settings)
    : impl_(std::make_unique<Impl>()), path_(path) {
  const int w = settings.width, h = settings.height;
  if (w <= 0 || h <= 0 || w % 2 != 0 || h % 2 != 0) {
    fail(kWho, ": width and height must be even and > 0 (H.264 in yuv420p), got ", w, " x ", h);
  }
  if (!(std::isfinite(settings.distance) && settings.distance > 0.0)) {
    fail(kWho, ": the camera distance must be finite and > 0, got ", settings.distance);
  }
  if (path.empty()) fail(kWho, ": no output file given");
  stride_ = videoStride(settings.fps, sampling_period);
  rate_ = videoFrameRate(stride_, sampling_period);
  Impl& r = *impl_;
  // Missing pieces first, before anything is started: OSMesa (at build time), then ffmpeg.
  if (!detail::offscreenRenderingBuilt()) {
    fail(kWho, ": idmpc was built without OSMesa, so no offscreen OpenGL context can be made "
               "(install libosmesa6-dev and rebuild)");
  }
  r.ffmpeg = ffmpegPath();
  if (r.ffmpeg[0] != '/') fail(kWho, ": IDMPC_FFMPEG must be an absolute path, got '", r.ffmpeg, "'");
  if (::access(r.ffmpeg.c_str(), X_OK) != 0) {
    fail(kWho, ": ffmpeg '", r.ffmpeg, "' is not an executable file (", std::strerror(errno),
         "); install Debian's ffmpeg (apt-get install ffmpeg) or set IDMPC_FFMPEG to its path");
  }
  r.renderer = std::make_unique<detail::OffscreenRenderer>(m, w, h, kWho);
  r.camera = {settings.lookat, settings.distance, settings.azimuth, settings.elevation};
  r.rgb.resize(static_cast<size_t>(w) * h * 3);

  // ffmpeg reads raw rgb24 frames on its stdin. "file:" makes it take the path as a file
  // name whatever it holds (a leading '-', a ':' or '|' would otherwise mean something).
  const std::vector<std::string> argv = {
      r.ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
      "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", std::to_string(w) + "x" + std::to_string(h),
      "-framerate", rate_.text(), "-i", "pipe:0", "-an",
      "-c:v", "libx264", "-preset", "veryfast", "-crf", "23", "-pix_fmt", "yuv420p",
      // One encoder thread: the control loop's timings share the machine with it.
      "-threads", "1", "-movflags", "+faststart", "file:" + path};
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int fds[2];
  // Close-on-exec: neither end leaks into ffmpeg (but its stdin, dup2'ed) or a later child.
  if (::pipe2(fds, O_CLOEXEC) != 0) fail(kWho, ": cannot make a pipe (", std::strerror(errno), ")");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  pid_t pid = -1;
  // posix_spawn takes the path as given: no PATH search, no shell.
  const int rc = ::posix_spawn(&pid, r.ffmpeg.c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    fail(kWho, ": cannot start '", r.ffmpeg, "' (", std::strerror(rc), ")");
  }
  r.fd = fds[1];
  r.pid = pid;
}

MujocoVideoWriter::~MujocoVideoWriter() = default;

bool MujocoVideoWriter::period(mjData_* d) {
  const bool due = frameDue();
  ++periods_;
  if (due) addFrame(d);
  return due;
}

void MujocoVideoWriter::addFrame(mjData_* d) {
  Impl& r = *impl_;
  if (r.fd < 0 || !r.error.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  r.renderer->render(d, r.camera, r.rgb.data());
  r.error = writeAll(r.fd, r.rgb.data(), r.rgb.size());
  if (!r.error.empty()) return;
  ++frames_;
  frame_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

void MujocoVideoWriter::finish() {
  Impl& r = *impl_;
  if (r.fd < 0 && r.pid < 0) return;
  const std::string closed = r.close();
  // ffmpeg's exit says more than the write that found it gone.
  const std::string why = !closed.empty() ? closed : r.error;
  if (!why.empty()) fail(kWho, ": writing '", path_, "' failed: ", why);
}

}  // namespace idmpc
