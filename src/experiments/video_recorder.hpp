#pragma once

// Internal to the experiments: a MujocoVideoWriter in a closed loop. Made before the loop
// (so a missing ffmpeg or OSMesa is an idmpc::Error before anything runs), fed once per
// control period with the configuration to show, finished into the summary's VideoRecord: a
// video that fails during the run does not lose the run's log and summary, the command
// reports the error after writing them.

#include <memory>
#include <ostream>
#include <string>

#include "idmpc/experiments/video_recording.hpp"

#ifdef IDMPC_HAVE_MUJOCO
#include "idmpc/sim/mujoco_video.hpp"

namespace idmpc::experiments {

class VideoRecorder {
 public:
  /// Renders views of `view_mjcf` (a model loaded for the video only), or of `m` when
  /// view_mjcf is empty (m must outlive the recorder). Nothing when the request is off.
  /// `camera` gives the view; its size and fps are the request's.
  VideoRecorder(const char* experiment, const VideoRequest& request, const std::string& view_mjcf,
                const mjModel_* m, double sampling_period, VideoSettings camera, std::ostream* progress);
  ~VideoRecorder();
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  /// At the start of every control period: on the periods that get a frame, the view's qpos
  /// (nq of the view model) is set from qpos, its kinematics computed (no physics: the plant's
  /// own data is not touched) and the frame written.
  void period(const double* qpos);
  /// Ends the video; the record goes into the summary.
  VideoRecord finish();

 private:
  const char* experiment_;
  std::ostream* progress_;
  mjModel_* owned_ = nullptr;  // the view model, when loaded here
  const mjModel_* model_ = nullptr;
  mjData_* view_ = nullptr;
  std::unique_ptr<MujocoVideoWriter> writer_;
};

}  // namespace idmpc::experiments
#endif
