#pragma once
/// The framebuffers a frame is drawn into (internal).

#include "render/detail/gl.hpp"

namespace totalsim::render::detail {

/// Framebuffers of one size and sample count: the draw target (multisampled or not, at output
/// size times the supersampling factor, with depth), an intermediate single-sampled buffer when
/// both multisampling and supersampling are on, and the output-size buffer that is read back.
struct RenderTargets {
  int width = 0;  // target pixels (output size times supersampling)
  int height = 0;
  int out_width = 0;
  int out_height = 0;
  int samples = 0;
  GLuint draw_fbo = 0;
  GLuint draw_color = 0;
  GLuint draw_depth = 0;
  GLuint mid_fbo = 0;  // resolved at target size (multisampled and supersampled only)
  GLuint mid_color = 0;
  GLuint final_fbo = 0;  // 0 if the draw target is already the output
  GLuint final_color = 0;

  /// Makes the targets for this output size, supersampling factor and sample count (0: not
  /// multisampled), keeping the current ones if they already match.
  void Ensure(int out_w, int out_h, int factor, int sample_count);
  /// Deletes every framebuffer and renderbuffer (the context must be current).
  void Release();
};

}  // namespace totalsim::render::detail
