#pragma once
/// The GL entry points of one context, for the back ends (internal). No GL header here: the
/// OSMesa back end includes <GL/osmesa.h> (and so <GL/gl.h>), which must not meet
/// <GL/glcorearb.h> in one file.

#include <memory>
#include <string>

namespace totalsim::render::detail {

struct GlFunctions;

/// Looks a GL function up by name ("glDrawArrays"); null when the driver lacks it.
using GetProcAddressFn = void* (*)(const char* name);

/// Every GL function the drawing code calls, loaded for one context.
class GlEntryPoints {
 public:
  /// Loads them through get_proc while the context is current. Throws std::runtime_error
  /// naming the back end and the first function the driver does not provide.
  GlEntryPoints(GetProcAddressFn get_proc, const std::string& backend_name);
  ~GlEntryPoints();
  GlEntryPoints(const GlEntryPoints&) = delete;
  GlEntryPoints& operator=(const GlEntryPoints&) = delete;

  /// Sends this thread's GL calls to these entry points (call after making the context current).
  void Bind() const;
  /// GL_RENDERER + ", OpenGL " + GL_VERSION of the context; it must be current and bound.
  std::string Description() const;
  /// glFinish on the context; it must be current and bound.
  void Finish() const;

 private:
  std::unique_ptr<GlFunctions> table_;
};

/// No GL table on this thread any more (after releasing its context).
void UnbindGl();

}  // namespace totalsim::render::detail
