#include "render/gl_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>

namespace hosm::app {

struct OffscreenGL::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  // the window-system buffer; MuJoCo draws into its own FBO
};

OffscreenGL::OffscreenGL(int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("OffscreenGL: bad size");
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (impl_->ctx == nullptr) throw std::runtime_error("OSMesa: cannot create an offscreen GL context");
  impl_->buffer.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(impl_->ctx);
    throw std::runtime_error("OSMesa: cannot make the offscreen context current");
  }
}

OffscreenGL::~OffscreenGL() {
  if (impl_ && impl_->ctx != nullptr) OSMesaDestroyContext(impl_->ctx);
}

std::string OffscreenGL::renderer() const {
  using GetString = const GLubyte* (*)(GLenum);
  auto get = reinterpret_cast<GetString>(OSMesaGetProcAddress("glGetString"));
  if (get == nullptr) return "unknown (no glGetString)";
  auto str = [&](GLenum e) {
    const GLubyte* s = get(e);
    return s != nullptr ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_RENDERER) + "; OpenGL " + str(GL_VERSION);
}

}  // namespace hosm::app
