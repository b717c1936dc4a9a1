// The only file that sees OSMesa; the drawing code includes <GL/glcorearb.h> instead.
#include "render/detail/osmesa_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

namespace totalsim::render {
namespace detail {
namespace {

/// The dummy default framebuffer (px): OSMesa wants one, the renderer never draws into it.
constexpr int kDummySize = 4;

std::string GlString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s == nullptr ? std::string("?") : std::string(reinterpret_cast<const char*>(s));
}

}  // namespace

OsmesaContext::OsmesaContext() : buffer_(kDummySize * kDummySize * 4, 0) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (ctx == nullptr) {
    throw std::runtime_error(
        "render: OSMesaCreateContextAttribs failed to create an OpenGL 3.3 core context "
        "(is libosmesa6 installed, and is libGL not linked as well?)");
  }
  context_ = ctx;
  try {
    MakeCurrent();
  } catch (...) {
    OSMesaDestroyContext(ctx);
    throw;
  }
  description_ = GlString(GL_RENDERER) + ", OpenGL " + GlString(GL_VERSION);
}

OsmesaContext::~OsmesaContext() {
  auto* ctx = static_cast<OSMesaContext>(context_);
  if (OSMesaGetCurrentContext() != ctx) {
    OSMesaMakeCurrent(ctx, buffer_.data(), GL_UNSIGNED_BYTE, kDummySize, kDummySize);
  }
  glFinish();
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(ctx);
}

void OsmesaContext::MakeCurrent() {
  auto* ctx = static_cast<OSMesaContext>(context_);
  if (OSMesaGetCurrentContext() == ctx) return;
  if (!OSMesaMakeCurrent(ctx, buffer_.data(), GL_UNSIGNED_BYTE, kDummySize, kDummySize)) {
    throw std::runtime_error("render: OSMesaMakeCurrent failed");
  }
  if (glGetString(GL_VERSION) == nullptr) {
    throw std::runtime_error(
        "render: OSMesa context has no GL_VERSION (GL calls are going to another library: "
        "do not link libGL together with libOSMesa)");
  }
}

}  // namespace detail

std::unique_ptr<OffscreenContext> CreateOffscreenContext(ContextBackend backend) {
  switch (backend) {
    case ContextBackend::kOsmesa:
      return std::make_unique<detail::OsmesaContext>();
  }
  throw std::runtime_error("render: unknown ContextBackend " +
                           std::to_string(static_cast<int>(backend)));
}

}  // namespace totalsim::render
