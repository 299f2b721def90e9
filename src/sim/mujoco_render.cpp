#include "idmpc/sim/mujoco_render.hpp"

#include <mujoco/mujoco.h>

#if defined(IDMPC_HAVE_OSMESA) && IDMPC_HAVE_OSMESA
#if __has_include(<stb/stb_image_write.h>)
#define IDMPC_STB_HEADER <stb/stb_image_write.h>
#elif __has_include(<stb_image_write.h>)
#define IDMPC_STB_HEADER <stb_image_write.h>
#endif
#endif

#if defined(IDMPC_HAVE_OSMESA) && IDMPC_HAVE_OSMESA && defined(IDMPC_STB_HEADER)

#include <vector>

#include "idmpc/error.hpp"
#include "mujoco_offscreen.hpp"

// The PNG writer, compiled here only (static: its symbols stay inside this library).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wpedantic"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include IDMPC_STB_HEADER
#pragma GCC diagnostic pop

namespace idmpc {

bool renderMujocoPng(const mjModel_* m, mjData_* d, const std::string& png_path, int width, int height,
                     const Vec3& lookat, double distance, double azimuth, double elevation, std::string* why) {
  if (why) why->clear();
  auto failWith = [why](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (m == nullptr || d == nullptr) return failWith("renderMujocoPng: null model or data");
  if (width <= 0 || height <= 0) return failWith("renderMujocoPng: width and height must be > 0");
  if (!(distance > 0.0)) return failWith("renderMujocoPng: distance must be > 0");
  std::vector<unsigned char> rgb(static_cast<size_t>(width) * height * 3);
  try {
    // A context for this one image (the video writer keeps one for a whole run).
    detail::OffscreenRenderer renderer(m, width, height, "renderMujocoPng");
    renderer.render(d, {lookat, distance, azimuth, elevation}, rgb.data());
  } catch (const Error& e) {
    return failWith(e.what());
  }
  if (!stbi_write_png(png_path.c_str(), width, height, 3, rgb.data(), width * 3)) {
    return failWith("renderMujocoPng: cannot write '" + png_path + "'");
  }
  return true;
}

}  // namespace idmpc

#else  // no OSMesa or no stb_image_write.h at build time

namespace idmpc {

bool renderMujocoPng(const mjModel_*, mjData_*, const std::string&, int, int, const Vec3&, double, double,
                     double, std::string* why) {
  if (why) {
#if defined(IDMPC_HAVE_OSMESA) && IDMPC_HAVE_OSMESA
    *why = "renderMujocoPng: idmpc was built without stb_image_write.h (install libstb-dev and rebuild)";
#else
    *why = "renderMujocoPng: idmpc was built without OSMesa, so no offscreen OpenGL context can be made "
           "(install libosmesa6-dev and rebuild)";
#endif
  }
  return false;
}

}  // namespace idmpc

#endif
