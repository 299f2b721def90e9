#pragma once

// A video of an experiment's run (docs/video.md): what was asked, and what was written. The
// video itself is a MujocoVideoWriter (include/idmpc/sim/mujoco_video.hpp), so it needs a
// build with MuJoCo and OSMesa, and /usr/bin/ffmpeg (or $IDMPC_FFMPEG) at run time.

#include <string>

namespace idmpc::experiments {

struct VideoRequest {
  std::string path;   ///< the .mp4 to write; empty: no video
  double fps = 50.0;  ///< target; one frame every round(1 / (fps * dt)) control periods
  int width = 640, height = 480;  ///< even
  bool on() const { return !path.empty(); }
};

struct VideoRecord {
  std::string path;        ///< empty: no video was asked
  int frames = 0;          ///< frames written
  int stride = 0;          ///< control periods per frame
  std::string frame_rate;  ///< exact, "num/den" (frames per second)
  double mean_frame_ms = 0.0;  ///< rendering and handing a frame to ffmpeg, per frame
  double finish_s = 0.0;       ///< waiting for ffmpeg at the end of the run
  std::string error;           ///< why the video failed during the run ("" if it did not)
};

/// Checks a request (fps finite and in (0, 1000], width and height even and in [2, 4096],
/// whether the video is on or not; on, a build with MuJoCo) for `experiment`'s validate();
/// an idmpc::Error names the bad value.
void validate(const char* experiment, const VideoRequest& v);

}  // namespace idmpc::experiments
