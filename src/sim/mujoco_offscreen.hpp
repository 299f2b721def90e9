#pragma once

// Internal to the mujoco layer (not installed): MuJoCo's renderer in an offscreen OSMesa
// context, shared by the PNG snapshots (mujoco_render.cpp, one renderer per call) and the
// video writer (mujoco_video.cpp, one renderer for the whole run).

#include <memory>
#include <string>

#include "idmpc/spatial/fwd.hpp"

struct mjModel_;
struct mjData_;

namespace idmpc::detail {

/// A free camera: looking at `lookat` from `distance`, `azimuth`, `elevation` (degrees).
struct FreeCamera {
  Vec3 lookat = Vec3::Zero();
  double distance = 1.0, azimuth = 90.0, elevation = -20.0;
};

/// True when this build can render offscreen (it was compiled with OSMesa).
bool offscreenRenderingBuilt();

/// One OSMesa context, mjvScene and mjrContext for a model, made once and freed by the
/// destructor. Every failure is an idmpc::Error whose message starts with `who`.
class OffscreenRenderer {
 public:
  /// Needs OSMesa at build time. m must outlive the renderer; a private copy with a larger
  /// offscreen framebuffer is made when m's visual.global.offwidth x offheight is too small.
  OffscreenRenderer(const mjModel_* m, int width, int height, const std::string& who);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders d (of a model with m's sizes) into rgb, width * height * 3 bytes, rows top-down
  /// (MuJoCo's are bottom-up). Geom groups 0-2 are shown.
  void render(mjData_* d, const FreeCamera& camera, unsigned char* rgb);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
  std::string who_;
};

}  // namespace idmpc::detail
