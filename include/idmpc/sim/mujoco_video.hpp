#pragma once

// Videos of a MuJoCo scene (docs/video.md): one offscreen OpenGL context (OSMesa) with its
// MuJoCo scene and renderer is kept for the whole run, every frame is rendered from an
// mjModel/mjData and streamed as raw rgb24 into an ffmpeg child process (started without a
// shell, from an argument vector), which encodes H.264 (libx264, yuv420p) into an .mp4.
// At the control period's real-time speed: one frame every stride() control periods, and the
// video's frame rate is exactly 1 / (stride * sampling_period).

#include <memory>
#include <string>

#include "idmpc/spatial/fwd.hpp"

struct mjModel_;
struct mjData_;

namespace idmpc {

/// What a video looks like: its size (even, for yuv420p), the frame rate aimed at, and a free
/// camera looking at `lookat` from `distance`, `azimuth`, `elevation` (degrees).
struct VideoSettings {
  int width = 640, height = 480;
  double fps = 50.0;  ///< target; the video gets 1 / (videoStride(fps, dt) * dt)
  Vec3 lookat = Vec3::Zero();
  double distance = 2.0, azimuth = 90.0, elevation = -20.0;
};

/// A frame rate as the rational num / den (ffmpeg's -framerate takes it so: no rounding).
struct FrameRate {
  long long num = 0, den = 1;
  double value() const { return static_cast<double>(num) / static_cast<double>(den); }
  std::string text() const { return std::to_string(num) + "/" + std::to_string(den); }
};

/// Control periods per video frame: max(1, round(1 / (fps * sampling_period))). Both must be
/// finite and > 0 (idmpc::Error otherwise).
int videoStride(double fps, double sampling_period);

/// 1 / (stride * sampling_period), reduced, the period counted in whole nanoseconds (exact for
/// every period given to 1 ns: 1e-3 s and stride 20 give 50/1, 2.5e-3 s and 8 give 50/1).
FrameRate videoFrameRate(int stride, double sampling_period);

/// The ffmpeg that encodes videos: $IDMPC_FFMPEG if set and not empty, else /usr/bin/ffmpeg
/// (an absolute path: no PATH search).
std::string ffmpegPath();

/// True when this idmpc was built with OSMesa, so that videos can be rendered.
bool mujocoVideoBuilt();

/// Writes one .mp4 from frames of one model. Not thread-safe (MuJoCo's error handler is
/// swapped while a frame renders); one writer at a time per thread.
class MujocoVideoWriter {
 public:
  /// Checks the settings (width, height > 0 and even, fps and sampling_period > 0), makes the
  /// renderer for m (which must outlive the writer) and starts ffmpeg writing `path`
  /// (overwritten; any characters). idmpc::Error, naming what is missing, when idmpc was
  /// built without OSMesa or ffmpeg is not an executable file.
  MujocoVideoWriter(const mjModel_* m, const std::string& path, double sampling_period,
                    const VideoSettings& settings);
  /// Ends the video if finish() was not called (errors are then dropped).
  ~MujocoVideoWriter();
  MujocoVideoWriter(const MujocoVideoWriter&) = delete;
  MujocoVideoWriter& operator=(const MujocoVideoWriter&) = delete;

  /// Called once per control period, with the state at its start (t = 0, dt, 2 dt, ...):
  /// renders and writes a frame at periods 0, stride, 2 stride, ... Returns whether it did.
  bool period(mjData_* d);
  /// Whether the next period() renders a frame (to bring d up to date only then).
  bool frameDue() const { return periods_ % stride_ == 0; }
  /// Renders d's current state (mj_kinematics or mj_forward must have run) as the next frame.
  /// When ffmpeg has stopped reading, the frame is dropped and finish() reports it.
  void addFrame(mjData_* d);
  /// Closes ffmpeg's input and waits for it; idmpc::Error if a frame could not be written or
  /// ffmpeg failed (its own messages are on stderr). Called again, does nothing.
  void finish();

  const std::string& path() const { return path_; }
  int stride() const { return stride_; }
  FrameRate frameRate() const { return rate_; }
  int frames() const { return frames_; }  ///< frames written
  /// Mean wall time per frame [ms]: rendering plus handing it to ffmpeg.
  double meanFrameMs() const { return frames_ > 0 ? frame_ms_ / frames_ : 0.0; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  int stride_ = 1;
  FrameRate rate_;
  int frames_ = 0, periods_ = 0;
  double frame_ms_ = 0.0;
};

}  // namespace idmpc
