#include "sim/renderer.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace uvd::sim {
namespace {

[[noreturn]] void egl_fail(const char* call) {
  char code[32];
  std::snprintf(code, sizeof(code), "0x%04x", eglGetError());
  throw std::runtime_error(std::string("EGL: ") + call + " failed (error " + code +
                           "); headless rendering needs Mesa's EGL (libegl-mesa0)");
}

}  // namespace

EglContext::EglContext() {
  setenv("EGL_PLATFORM", "surfaceless", 0);
  // One llvmpipe thread: at 224 x 224 it is faster than several on a shared 2-core machine.
  setenv("LP_NUM_THREADS", "1", 0);
  EGLDisplay display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (display == EGL_NO_DISPLAY) egl_fail("eglGetDisplay");
  if (!eglInitialize(display, nullptr, nullptr)) egl_fail("eglInitialize");
  display_ = display;
  const EGLint config_attributes[] = {EGL_RED_SIZE,
                                      8,
                                      EGL_GREEN_SIZE,
                                      8,
                                      EGL_BLUE_SIZE,
                                      8,
                                      EGL_ALPHA_SIZE,
                                      8,
                                      EGL_DEPTH_SIZE,
                                      24,
                                      EGL_STENCIL_SIZE,
                                      8,
                                      EGL_SURFACE_TYPE,
                                      EGL_PBUFFER_BIT,
                                      EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_BIT,
                                      EGL_NONE};
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(display, config_attributes, &config, 1, &count) || count < 1) {
    eglTerminate(display);
    egl_fail("eglChooseConfig");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    eglTerminate(display);
    egl_fail("eglBindAPI(OpenGL)");
  }
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) {
    eglTerminate(display);
    egl_fail("eglCreateContext");
  }
  context_ = context;
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    eglDestroyContext(display, context);
    eglTerminate(display);
    egl_fail("eglMakeCurrent (surfaceless)");
  }
  // glGetString through EGL so the library does not link libGL itself (MuJoCo loads it).
  using GetString = const unsigned char* (*)(unsigned int);
  constexpr unsigned int kGlRenderer = 0x1F01;
  auto get_string = reinterpret_cast<GetString>(eglGetProcAddress("glGetString"));
  const auto* name = get_string ? reinterpret_cast<const char*>(get_string(kGlRenderer)) : nullptr;
  renderer_ = name ? name : "unknown";
}

EglContext::~EglContext() {
  // The display is shared by every context of the process: never eglTerminate it here.
  if (eglGetCurrentContext() == context_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  eglDestroyContext(display_, context_);
}

void EglContext::make_current() {
  if (eglGetCurrentContext() != context_ &&
      !eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
    egl_fail("eglMakeCurrent (surfaceless)");
  }
}

Renderer::Renderer(const mjModel* model, int width, int height, const std::string& camera)
    : width_(width), height_(height) {
  if (width < 1 || width > 4096) {
    throw std::invalid_argument("render width: " + std::to_string(width) + " not in [1, 4096]");
  }
  if (height < 1 || height > 4096) {
    throw std::invalid_argument("render height: " + std::to_string(height) + " not in [1, 4096]");
  }
  const int camera_id = mj_name2id(model, mjOBJ_CAMERA, camera.c_str());
  if (camera_id < 0) throw std::invalid_argument("render camera: no camera named '" + camera + "'");
  egl_ = std::make_unique<EglContext>();

  mjv_defaultCamera(&camera_);
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = camera_id;
  mjv_defaultOption(&option_);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjv_makeScene(model, &scene_, 2000);
  // The offscreen buffer takes its size from the model; use a copy sized for this renderer.
  mjModel* sized = mj_copyModel(nullptr, model);
  sized->vis.global.offwidth = width;
  sized->vis.global.offheight = height;
  mjr_makeContext(sized, &context_, mjFONTSCALE_100);
  mj_deleteModel(sized);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("MuJoCo: offscreen framebuffer not available");
  }
}

Renderer::~Renderer() {
  egl_->make_current();
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

cv::Mat Renderer::render(const mjModel* model, const mjData* data) {
  egl_->make_current();
  mjv_updateScene(model, const_cast<mjData*>(data), &option_, nullptr, &camera_, mjCAT_ALL,
                  &scene_);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  mjr_render(viewport, &scene_, &context_);
  cv::Mat bottom_up(height_, width_, CV_8UC3);
  mjr_readPixels(bottom_up.data, nullptr, viewport, &context_);
  cv::Mat image;
  cv::flip(bottom_up, image, 0);
  return image;
}

}  // namespace uvd::sim
