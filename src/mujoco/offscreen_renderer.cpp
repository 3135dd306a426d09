#include "omniwbc/mujoco/offscreen_renderer.hpp"

#include <cstring>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "omniwbc/core/error.hpp"
#include "omniwbc/mujoco/mujoco_messages.hpp"

namespace omniwbc {

struct OffscreenRenderer::Gl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

namespace {

std::string eglError(const char* what) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s failed (EGL error 0x%x)", what, static_cast<unsigned>(eglGetError()));
  return buf;
}

EGLDisplay surfacelessDisplay() {
  // Mesa's surfaceless platform needs neither X nor a GPU (llvmpipe renders in software).
  auto get = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get) {
    EGLDisplay d = get(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) return d;
  }
  return eglGetDisplay(EGL_DEFAULT_DISPLAY);
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(const mjModel* model)
    : gl_(new Gl), m_(model), width_(model->vis.global.offwidth), height_(model->vis.global.offheight) {
  mujoco::installHandlers();
  auto fail = [&](const std::string& why) {
    if (gl_->display != EGL_NO_DISPLAY) {
      if (gl_->context != EGL_NO_CONTEXT) eglDestroyContext(gl_->display, gl_->context);
      eglTerminate(gl_->display);
    }
    delete gl_;
    gl_ = nullptr;
    throw Error("offscreen rendering", why + " (install libegl-mesa0 and libgl1-mesa-dri, or set mujoco.frames false)");
  };
  gl_->display = surfacelessDisplay();
  EGLint major = 0, minor = 0;
  if (gl_->display == EGL_NO_DISPLAY || !eglInitialize(gl_->display, &major, &minor)) fail(eglError("eglInitialize"));
  const EGLint attributes[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_DEPTH_SIZE, 24,
                               EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!eglChooseConfig(gl_->display, attributes, &config, 1, &n) || n < 1) fail(eglError("eglChooseConfig"));
  if (!eglBindAPI(EGL_OPENGL_API)) fail(eglError("eglBindAPI"));
  gl_->context = eglCreateContext(gl_->display, config, EGL_NO_CONTEXT, nullptr);
  if (gl_->context == EGL_NO_CONTEXT) fail(eglError("eglCreateContext"));
  if (!eglMakeCurrent(gl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, gl_->context)) fail(eglError("eglMakeCurrent"));
  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  if (!mujoco::guarded([&] {
        mjv_makeScene(m_, &scene_, 4000);
        mjr_makeContext(m_, &context_, mjFONTSCALE_100);
        mjr_setBuffer(mjFB_OFFSCREEN, &context_);
      }))
    fail(std::string("MuJoCo's renderer: ") + mujoco::threadGuard().error);
  if (context_.currentBuffer != mjFB_OFFSCREEN) fail("MuJoCo has no offscreen buffer");
  camera_.type = mjCAMERA_FREE;
  camera_.distance = 2.7;
  camera_.elevation = -20;
  camera_.azimuth = 135;
  rgb_.resize(static_cast<std::size_t>(width_) * height_ * 3);
  flipped_.resize(rgb_.size());
}

OffscreenRenderer::~OffscreenRenderer() {
  if (!gl_) return;
  eglMakeCurrent(gl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, gl_->context);
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  eglMakeCurrent(gl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(gl_->display, gl_->context);
  eglTerminate(gl_->display);
  delete gl_;
}

const std::vector<unsigned char>& OffscreenRenderer::render(const mjData* d, int track) {
  eglMakeCurrent(gl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, gl_->context);
  // Look at a point above the tracked body (the chassis), so the arm is in view.
  for (int k = 0; k < 3; ++k) camera_.lookat[k] = d->xpos[3 * track + k];
  camera_.lookat[2] += 0.35;
  mjv_updateScene(m_, const_cast<mjData*>(d), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(rgb_.data(), nullptr, viewport, &context_);
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y)  // OpenGL rows start at the bottom
    std::memcpy(flipped_.data() + row * y, rgb_.data() + row * (height_ - 1 - y), row);
  return flipped_;
}

}  // namespace omniwbc
