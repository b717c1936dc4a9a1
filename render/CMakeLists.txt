# Off-screen pictures of runs: OpenGL core profile on OSMesa (llvmpipe), text with FreeType,
# PNG with libpng. Reads the plain config headers of sim/ and localization/ (header-only), does
# not link Bullet or any other component.
totalsim_component(totalsim_render
  SOURCES camera.cpp example_scene.cpp font_atlas.cpp mesh_builder.cpp osmesa_context.cpp
          png_io.cpp renderer.cpp scene.cpp
  DEPS Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::OSMESA PkgConfig::FREETYPE PNG::PNG)
target_compile_definitions(totalsim_render PRIVATE GL_GLEXT_PROTOTYPES)
