#pragma once
/// @file Headless offscreen rendering of a MuJoCo model with EGL (Mesa llvmpipe, surfaceless).

#include <mujoco/mujoco.h>

#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace uvd::sim {

/// An EGL display plus an OpenGL context made current on the calling thread, without any
/// window or pbuffer (EGL_KHR_surfaceless_context). Sets EGL_PLATFORM=surfaceless and
/// LP_NUM_THREADS=1 (llvmpipe) unless the environment already set them.
class EglContext {
 public:
  /// Throws std::runtime_error naming the EGL call that failed.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes this context current on the calling thread (if it is not already).
  void make_current();
  /// GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& renderer() const { return renderer_; }

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string renderer_;
};

/// Renders RGB images of one model from a named fixed camera into an offscreen buffer. Several
/// renderers may coexist; each makes its own context current when it renders. Use a renderer on
/// the thread that created it.
class Renderer {
 public:
  /// `width` x `height` in pixels (1..4096). Throws std::invalid_argument for a bad size or an
  /// unknown camera, std::runtime_error if EGL or MuJoCo's GL context cannot be created.
  Renderer(const mjModel* model, int width, int height, const std::string& camera = "front");
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The current state as a CV_8UC3 RGB image (top row first).
  cv::Mat render(const mjModel* model, const mjData* data);

  /// Image width.
  int width() const { return width_; }
  /// Image height.
  int height() const { return height_; }
  /// GL_RENDERER of the context.
  const std::string& gl_renderer() const { return egl_->renderer(); }

 private:
  std::unique_ptr<EglContext> egl_;
  int width_;
  int height_;
  mjvCamera camera_;
  mjvOption option_;
  mjvScene scene_;
  mjrContext context_;
};

}  // namespace uvd::sim
