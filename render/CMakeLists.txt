# Off-screen pictures of runs: OpenGL core profile on OSMesa or EGL (llvmpipe without a GPU),
# text with FreeType, PNG with libpng. Reads the plain config headers of sim/ and localization/
# (header-only), does not link Bullet or any other component. No libGL is linked: GL calls go
# through each context's own entry points (render/detail/gl.hpp).
set(_backend_sources)
set(_backend_deps)
if(TOTALSIM_HAVE_OSMESA)
  list(APPEND _backend_sources osmesa_context.cpp)
  list(APPEND _backend_deps PkgConfig::OSMESA)
endif()
if(TOTALSIM_HAVE_EGL)
  list(APPEND _backend_sources egl_context.cpp)
  list(APPEND _backend_deps PkgConfig::EGL)
endif()
totalsim_component(totalsim_render
  SOURCES camera.cpp example_scene.cpp font_atlas.cpp gl_entry_points.cpp mesh_builder.cpp
          offscreen_context.cpp png_io.cpp renderer.cpp scene.cpp ${_backend_sources}
  DEPS totalsim_core Eigen3::Eigen
  PRIVATE_DEPS ${_backend_deps} PkgConfig::FREETYPE PNG::PNG)
target_compile_definitions(totalsim_render PRIVATE
  TOTALSIM_HAVE_OSMESA=$<BOOL:${TOTALSIM_HAVE_OSMESA}> TOTALSIM_HAVE_EGL=$<BOOL:${TOTALSIM_HAVE_EGL}>)
