#include "idmpc/experiments/video_recording.hpp"

#include <chrono>
#include <cmath>

#include "idmpc/error.hpp"
#include "video_recorder.hpp"

#ifdef IDMPC_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace idmpc::experiments {

void validate(const char* experiment, const VideoRequest& v) {
  // The frame rate and size are checked with or without a video (every option is).
  if (!(std::isfinite(v.fps) && v.fps > 0.0 && v.fps <= 1000.0)) {
    fail(experiment, ": the video's frame rate (--video-fps) must be finite and in (0, 1000], got ", v.fps);
  }
  for (int n : {v.width, v.height}) {
    if (n < 2 || n > 4096 || n % 2 != 0) {
      fail(experiment, ": the video's width and height must be even and in [2, 4096], got ", v.width, " x ",
           v.height);
    }
  }
#ifndef IDMPC_HAVE_MUJOCO
  if (v.on()) fail(experiment, ": --video renders with MuJoCo, and this idmpc was built without it (install "
       "libmujoco-dev and libqhull-dev, then rebuild)");
#endif
}

#ifdef IDMPC_HAVE_MUJOCO
VideoRecorder::VideoRecorder(const char* experiment, const VideoRequest& request, const std::string& view_mjcf,
                             const mjModel_* m, double sampling_period, VideoSettings camera,
                             std::ostream* progress)
    : experiment_(experiment), progress_(progress), model_(m) {
  if (!request.on()) return;
  if (!view_mjcf.empty()) {
    char error[1000] = "";
    owned_ = mj_loadXML(view_mjcf.c_str(), nullptr, error, sizeof(error));
    if (owned_ == nullptr) fail(experiment, ": cannot load the video's view ", view_mjcf, ": ", error);
    model_ = owned_;
  }
  view_ = mj_makeData(model_);
  if (view_ == nullptr) {
    if (owned_) mj_deleteModel(owned_);
    fail(experiment, ": cannot make the video's MuJoCo data");
  }
  camera.width = request.width;
  camera.height = request.height;
  camera.fps = request.fps;
  try {
    writer_ = std::make_unique<MujocoVideoWriter>(model_, request.path, sampling_period, camera);
  } catch (...) {
    mj_deleteData(view_);
    if (owned_) mj_deleteModel(owned_);
    throw;
  }
  if (progress_) {
    *progress_ << experiment_ << ": video " << request.path << ", " << request.width << "x" << request.height
               << ", a frame every " << writer_->stride() << " control periods ("
               << writer_->frameRate().text() << " fps, real time)\n";
  }
}

VideoRecorder::~VideoRecorder() {
  writer_.reset();  // before the model it renders
  if (view_) mj_deleteData(view_);
  if (owned_) mj_deleteModel(owned_);
}

void VideoRecorder::period(const double* qpos) {
  if (!writer_) return;
  if (writer_->frameDue()) {
    mju_copy(view_->qpos, qpos, model_->nq);
    // Poses, then the lights' and cameras' (which follow them): what the scene is drawn from.
    mj_kinematics(model_, view_);
    mj_comPos(model_, view_);
    mj_camlight(model_, view_);
  }
  writer_->period(view_);
}

VideoRecord VideoRecorder::finish() {
  VideoRecord r;
  if (!writer_) return r;
  r.path = writer_->path();
  r.stride = writer_->stride();
  r.frame_rate = writer_->frameRate().text();
  const auto start = std::chrono::steady_clock::now();
  try {
    writer_->finish();
  } catch (const Error& e) {
    r.error = e.what();
  }
  r.finish_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.frames = writer_->frames();
  r.mean_frame_ms = writer_->meanFrameMs();
  if (progress_) {
    *progress_ << experiment_ << ": video " << r.path << ": " << r.frames << " frames, " << r.mean_frame_ms
               << " ms per frame" << (r.error.empty() ? "" : ", FAILED: " + r.error) << "\n";
  }
  return r;
}
#endif

}  // namespace idmpc::experiments
