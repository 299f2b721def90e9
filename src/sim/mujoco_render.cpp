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

#include <GL/osmesa.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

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

namespace {

// mju_error's default handler exits the process. During a render its handler is replaced by
// one that records the message and longjmps back to guardedRun (MuJoCo's renderer is C: no
// C++ exception may unwind through it). Only trivially destructible objects live in the
// frames jumped over.
thread_local std::jmp_buf* t_jump = nullptr;
thread_local char t_message[1024];

void onMujocoError(const char* msg) {
  std::snprintf(t_message, sizeof(t_message), "%s", msg ? msg : "(no message)");
  if (t_jump) std::longjmp(*t_jump, 1);
}

struct RenderJob {
  const mjModel* m;
  mjData* d;
  int width, height;
  const mjvOption* opt;
  mjvCamera* cam;
  mjvScene* scn;
  mjrContext* con;
  unsigned char* rgb;  // width * height * 3, bottom-up
  const char* failure;  // set by renderJob before a check that fails
};

void renderJob(RenderJob* job) {
  mjv_makeScene(job->m, job->scn, 2000);
  mjr_makeContext(job->m, job->con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, job->con);
  if (job->con->currentBuffer != mjFB_OFFSCREEN) {
    job->failure = "MuJoCo's offscreen framebuffer is not available in this OpenGL context";
    return;
  }
  mjv_updateScene(job->m, job->d, job->opt, nullptr, job->cam, mjCAT_ALL, job->scn);
  const mjrRect viewport = {0, 0, job->width, job->height};
  mjr_render(viewport, job->scn, job->con);
  mjr_readPixels(job->rgb, nullptr, viewport, job->con);
}

/// Runs renderJob with mju_error redirected; false (message in t_message) if it fired.
bool guardedRun(RenderJob* job) {
  std::jmp_buf env;
  void (*const previous)(const char*) = mju_user_error;
  t_jump = &env;
  mju_user_error = onMujocoError;
  if (setjmp(env) != 0) {
    mju_user_error = previous;
    t_jump = nullptr;
    return false;
  }
  renderJob(job);
  mju_user_error = previous;
  t_jump = nullptr;
  return true;
}

bool failWith(std::string* why, const std::string& reason) {
  if (why) *why = reason;
  return false;
}

}  // namespace

bool renderMujocoPng(const mjModel_* m, mjData_* d, const std::string& png_path, int width, int height,
                     const Vec3& lookat, double distance, double azimuth, double elevation, std::string* why) {
  if (why) why->clear();
  if (m == nullptr || d == nullptr) return failWith(why, "renderMujocoPng: null model or data");
  if (width <= 0 || height <= 0) return failWith(why, "renderMujocoPng: width and height must be > 0");
  if (!(distance > 0.0)) return failWith(why, "renderMujocoPng: distance must be > 0");

  // The offscreen framebuffer has the model's visual.global.offwidth x offheight; a copy with
  // a larger one is rendered when the image does not fit.
  mjModel* copy = nullptr;
  const mjModel* model = m;
  if (m->vis.global.offwidth < width || m->vis.global.offheight < height) {
    copy = mj_copyModel(nullptr, m);
    if (copy == nullptr) return failWith(why, "renderMujocoPng: cannot copy the model");
    if (copy->vis.global.offwidth < width) copy->vis.global.offwidth = width;
    if (copy->vis.global.offheight < height) copy->vis.global.offheight = height;
    model = copy;
  }

  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (ctx == nullptr) {
    if (copy) mj_deleteModel(copy);
    return failWith(why, "renderMujocoPng: OSMesaCreateContextExt failed (no offscreen OpenGL context)");
  }
  std::vector<unsigned char> window(static_cast<size_t>(width) * height * 4);
  if (!OSMesaMakeCurrent(ctx, window.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(ctx);
    if (copy) mj_deleteModel(copy);
    return failWith(why, "renderMujocoPng: OSMesaMakeCurrent failed");
  }

  mjvOption opt;
  mjv_defaultOption(&opt);
  for (int g = 0; g < mjNGROUP; ++g) opt.geomgroup[g] = g < 3 ? 1 : 0;
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;
  for (int k = 0; k < 3; ++k) cam.lookat[k] = lookat[k];
  cam.distance = distance;
  cam.azimuth = azimuth;
  cam.elevation = elevation;
  mjvScene scn;
  mjv_defaultScene(&scn);
  mjrContext con;
  mjr_defaultContext(&con);
  std::vector<unsigned char> rgb(static_cast<size_t>(width) * height * 3);

  RenderJob job{model, d, width, height, &opt, &cam, &scn, &con, rgb.data(), nullptr};
  const bool ran = guardedRun(&job);
  std::string reason;
  if (!ran) {
    reason = std::string("renderMujocoPng: MuJoCo error: ") + t_message;
  } else if (job.failure != nullptr) {
    reason = std::string("renderMujocoPng: ") + job.failure;
  }

  mjr_freeContext(&con);
  mjv_freeScene(&scn);
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(ctx);
  if (copy) mj_deleteModel(copy);
  if (!reason.empty()) return failWith(why, reason);

  // OpenGL rows are bottom-up; PNG rows top-down.
  const size_t row = static_cast<size_t>(width) * 3;
  std::vector<unsigned char> flipped(rgb.size());
  for (int r = 0; r < height; ++r) {
    std::memcpy(flipped.data() + r * row, rgb.data() + (height - 1 - r) * row, row);
  }
  if (!stbi_write_png(png_path.c_str(), width, height, 3, flipped.data(), static_cast<int>(row))) {
    return failWith(why, "renderMujocoPng: cannot write '" + png_path + "'");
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
