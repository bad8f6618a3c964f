#pragma once
// An offscreen OpenGL context without a display or GPU: Mesa's OSMesa (software llvmpipe).
//
// MuJoCo 2.2.2 (Debian) loads its GL entry points in mjr_makeContext through its bundled
// glad loader, which looks for OSMesaGetProcAddress among the loaded libraries before
// trying EGL and GLX, so an OSMesa context made current on this thread is picked up as long
// as libOSMesa is linked (checked in tests/unit/test_video.cpp). Our own GL calls (the
// renderer string) also go through OSMesaGetProcAddress: a plain glGetString may bind to
// glvnd's libGL, which has no current context here and returns null.
#include <memory>
#include <string>
#include <vector>

namespace hosm::app {

class OffscreenGL {
 public:
  /// Creates an RGBA context with a 24-bit depth and 8-bit stencil buffer of w×h and makes
  /// it current on the calling thread. Throws std::runtime_error on failure.
  OffscreenGL(int width, int height);
  ~OffscreenGL();
  OffscreenGL(const OffscreenGL&) = delete;
  OffscreenGL& operator=(const OffscreenGL&) = delete;

  /// GL_RENDERER and GL_VERSION ("llvmpipe (LLVM 15.0.6, 256 bits); 4.5 (Compatibility ...)").
  [[nodiscard]] std::string renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hosm::app
