#include "mujoco_offscreen.hpp"

#include <mujoco/mujoco.h>

#include "idmpc/error.hpp"

#if defined(IDMPC_HAVE_OSMESA) && IDMPC_HAVE_OSMESA

#include <GL/osmesa.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

namespace idmpc::detail {

namespace {

// mju_error's default handler exits the process. During a MuJoCo rendering call its handler
// is replaced by one that records the message and longjmps back to guarded() (MuJoCo's
// renderer is C: no C++ exception may unwind through it). Only trivially destructible
// objects live in the frames jumped over.
thread_local std::jmp_buf* t_jump = nullptr;
thread_local char t_message[1024];

void onMujocoError(const char* msg) {
  std::snprintf(t_message, sizeof(t_message), "%s", msg ? msg : "(no message)");
  if (t_jump) std::longjmp(*t_jump, 1);
}

/// Runs fn(arg) with mju_error redirected; false (message in t_message) if it fired.
bool guarded(void (*fn)(void*), void* arg) {
  std::jmp_buf env;
  void (*const previous)(const char*) = mju_user_error;
  t_jump = &env;
  mju_user_error = onMujocoError;
  if (setjmp(env) != 0) {
    mju_user_error = previous;
    t_jump = nullptr;
    return false;
  }
  fn(arg);
  mju_user_error = previous;
  t_jump = nullptr;
  return true;
}

}  // namespace

bool offscreenRenderingBuilt() { return true; }

struct OffscreenRenderer::Impl {
  mjModel* copy = nullptr;  // with a large enough offscreen framebuffer, or null
  const mjModel* model = nullptr;
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> window;  // OSMesa's own colour buffer (MuJoCo draws into its FBO)
  bool made = false;                  // scn and con were made (and must be freed)
  mjvOption opt;
  mjvScene scn;
  mjrContext con;
  std::vector<unsigned char> bottom_up;
  // For the guarded calls (plain data: they may be jumped over).
  mjData* d = nullptr;
  mjvCamera cam;
  int width = 0, height = 0;
  const char* failure = nullptr;

  static void make(void* self) {
    Impl& r = *static_cast<Impl*>(self);
    mjv_makeScene(r.model, &r.scn, 2000);
    mjr_makeContext(r.model, &r.con, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &r.con);
    if (r.con.currentBuffer != mjFB_OFFSCREEN) {
      r.failure = "MuJoCo's offscreen framebuffer is not available in this OpenGL context";
    }
  }
  static void draw(void* self) {
    Impl& r = *static_cast<Impl*>(self);
    mjr_setBuffer(mjFB_OFFSCREEN, &r.con);
    mjv_updateScene(r.model, r.d, &r.opt, nullptr, &r.cam, mjCAT_ALL, &r.scn);
    const mjrRect viewport = {0, 0, r.width, r.height};
    mjr_render(viewport, &r.scn, &r.con);
    mjr_readPixels(r.bottom_up.data(), nullptr, viewport, &r.con);
  }
  // The context must be current for every MuJoCo rendering call: another renderer (a PNG
  // snapshot between two video frames) may have made its own current in between.
  bool makeCurrent() { return OSMesaMakeCurrent(ctx, window.data(), GL_UNSIGNED_BYTE, width, height); }

  ~Impl() {
    if (made && makeCurrent()) {
      mjr_freeContext(&con);
      mjv_freeScene(&scn);
    }
    if (ctx) {
      OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
      OSMesaDestroyContext(ctx);
    }
    if (copy) mj_deleteModel(copy);
  }
};

OffscreenRenderer::OffscreenRenderer(const mjModel_* m, int width, int height, const std::string& who)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height), who_(who) {
  if (m == nullptr) fail(who_, ": null model");
  if (width <= 0 || height <= 0) fail(who_, ": width and height must be > 0, got ", width, " x ", height);
  Impl& r = *impl_;
  r.width = width;
  r.height = height;
  r.model = m;
  // The offscreen framebuffer has the model's visual.global.offwidth x offheight; a copy with
  // a larger one is rendered when the image does not fit.
  if (m->vis.global.offwidth < width || m->vis.global.offheight < height) {
    r.copy = mj_copyModel(nullptr, m);
    if (r.copy == nullptr) fail(who_, ": cannot copy the model");
    if (r.copy->vis.global.offwidth < width) r.copy->vis.global.offwidth = width;
    if (r.copy->vis.global.offheight < height) r.copy->vis.global.offheight = height;
    r.model = r.copy;
  }
  r.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (r.ctx == nullptr) fail(who_, ": OSMesaCreateContextExt failed (no offscreen OpenGL context)");
  r.window.resize(static_cast<size_t>(width) * height * 4);
  if (!r.makeCurrent()) fail(who_, ": OSMesaMakeCurrent failed");
  mjv_defaultOption(&r.opt);
  for (int g = 0; g < mjNGROUP; ++g) r.opt.geomgroup[g] = g < 3 ? 1 : 0;
  mjv_defaultCamera(&r.cam);
  r.cam.type = mjCAMERA_FREE;
  mjv_defaultScene(&r.scn);
  mjr_defaultContext(&r.con);
  r.bottom_up.resize(static_cast<size_t>(width) * height * 3);
  r.made = true;  // from here on the destructor frees them (freeing defaults is harmless)
  if (!guarded(&Impl::make, &r)) fail(who_, ": MuJoCo error: ", t_message);
  if (r.failure) fail(who_, ": ", r.failure);
}

OffscreenRenderer::~OffscreenRenderer() = default;

void OffscreenRenderer::render(mjData_* d, const FreeCamera& camera, unsigned char* rgb) {
  if (d == nullptr) fail(who_, ": null data");
  Impl& r = *impl_;
  if (!r.makeCurrent()) fail(who_, ": OSMesaMakeCurrent failed");
  r.d = d;
  for (int k = 0; k < 3; ++k) r.cam.lookat[k] = camera.lookat[k];
  r.cam.distance = camera.distance;
  r.cam.azimuth = camera.azimuth;
  r.cam.elevation = camera.elevation;
  const bool ran = guarded(&Impl::draw, &r);
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  if (!ran) fail(who_, ": MuJoCo error: ", t_message);
  // OpenGL rows are bottom-up; images' top-down.
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::memcpy(rgb + y * row, r.bottom_up.data() + (height_ - 1 - y) * row, row);
  }
}

}  // namespace idmpc::detail

#else  // no OSMesa at build time

namespace idmpc::detail {

bool offscreenRenderingBuilt() { return false; }

struct OffscreenRenderer::Impl {};

OffscreenRenderer::OffscreenRenderer(const mjModel_*, int width, int height, const std::string& who)
    : width_(width), height_(height), who_(who) {
  fail(who_, ": idmpc was built without OSMesa, so no offscreen OpenGL context can be made "
             "(install libosmesa6-dev and rebuild)");
}

OffscreenRenderer::~OffscreenRenderer() = default;

void OffscreenRenderer::render(mjData_*, const FreeCamera&, unsigned char*) {
  fail(who_, ": idmpc was built without OSMesa");
}

}  // namespace idmpc::detail

#endif
