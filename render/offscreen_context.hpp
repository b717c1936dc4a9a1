#pragma once
/// A headless OpenGL context (core profile, 3.3 or newer). The drawing code only needs one
/// to be current; it renders into its own framebuffer objects and never touches a window or
/// a default framebuffer, so another back end (EGL surfaceless on llvmpipe) can be added here
/// without changing it.

#include <memory>
#include <string>

namespace totalsim::render {

/// The available back ends.
enum class ContextBackend {
  kOsmesa,  ///< Mesa's off-screen library (llvmpipe); no display, no GPU needed
};

/// An OpenGL context that needs no display. Not copyable; one thread at a time.
class OffscreenContext {
 public:
  virtual ~OffscreenContext() = default;
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  /// Makes the context current on the calling thread. Throws std::runtime_error on failure.
  virtual void MakeCurrent() = 0;
  /// The back end.
  virtual ContextBackend backend() const = 0;
  /// GL_RENDERER and GL_VERSION, for logs (e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 ...").
  virtual std::string Description() const = 0;

 protected:
  OffscreenContext() = default;
};

/// Creates a context with the given back end. Throws std::runtime_error with the reason if the
/// back end is not available or gives no core profile of at least OpenGL 3.3.
std::unique_ptr<OffscreenContext> CreateOffscreenContext(
    ContextBackend backend = ContextBackend::kOsmesa);

}  // namespace totalsim::render
