#pragma once
/// The OSMesa back end of OffscreenContext (internal: create it through
/// CreateOffscreenContext).

#include <memory>
#include <string>
#include <vector>

#include "render/detail/gl_entry_points.hpp"
#include "render/offscreen_context.hpp"

namespace totalsim::render::detail {

/// An OSMesa core-profile context. The OSMesa colour buffer is a small dummy: all drawing
/// goes to framebuffer objects.
class OsmesaContext final : public OffscreenContext {
 public:
  /// Creates the context and makes it current. Throws std::runtime_error on failure.
  OsmesaContext();
  /// Tears down in the order Mesa needs: glFinish, release, destroy.
  ~OsmesaContext() override;

  void MakeCurrent() override;
  ContextBackend backend() const override { return ContextBackend::kOsmesa; }
  std::string Description() const override { return description_; }

 private:
  void* context_ = nullptr;  // OSMesaContext, kept opaque so that osmesa.h stays in the .cpp
  std::vector<unsigned char> buffer_;
  std::unique_ptr<GlEntryPoints> gl_;
  std::string description_;
};

}  // namespace totalsim::render::detail
