#pragma once
/// The renderer's two GLSL programs and the vertex arrays that feed them (internal): the world
/// program (position, normal, colour; optional Lambert shading) and the overlay program
/// (pixel position, atlas texel, colour; text coverage from the glyph atlas).

#include "render/detail/gl.hpp"

namespace totalsim::render::detail {

struct ShaderPrograms {
  GLuint world_program = 0;
  GLuint overlay_program = 0;
  GLuint world_vao = 0;  ///< WorldVertex layout over world_vbo
  GLuint world_vbo = 0;
  GLuint overlay_vao = 0;  ///< OverlayVertex layout over overlay_vbo
  GLuint overlay_vbo = 0;

  /// Compiles and links both programs and sets up the vertex arrays, in the current context.
  /// Throws std::runtime_error with the GL info log on a compile or link failure.
  void Create();
  /// Deletes everything Create() made (the context must be current).
  void Release();
};

}  // namespace totalsim::render::detail
