#pragma once

// Headless snapshots of a MuJoCo scene: an offscreen OpenGL context (OSMesa, software
// rendering, no display needed) is made, the scene is rendered with MuJoCo's own renderer
// into its offscreen framebuffer, and the pixels are written to a PNG. The context is made
// and freed on every call: meant for a few snapshots; videos keep one (mujoco_video.hpp).

#include <string>

#include "idmpc/spatial/fwd.hpp"

struct mjModel_;
struct mjData_;

namespace idmpc {

/// Renders the current state of a MuJoCo model/data offscreen to a PNG file (width x height),
/// with a free camera looking at `lookat` from `distance`, `azimuth`, `elevation` (degrees).
/// Geom groups 0-2 are shown. d is only read for the scene (mjv_updateScene takes it
/// non-const). Returns false (and fills *why, if given) when no offscreen OpenGL context can
/// be made here (idmpc built without OSMesa, or the context/renderer fails), or the PNG
/// cannot be written. Not thread-safe: MuJoCo's error handler is swapped during the call.
bool renderMujocoPng(const mjModel_* m, mjData_* d, const std::string& png_path, int width, int height,
                     const Vec3& lookat, double distance, double azimuth, double elevation, std::string* why);

}  // namespace idmpc
