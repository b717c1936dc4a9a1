# Renderer tests: pixels at projected positions, determinism, empty environment, repeated
# context creation, PNG round trip. Small pictures keep the suite fast.
totalsim_tests_in_directory(DEPS totalsim_render)
# A build configured for both back ends (the default) must have both: their tests then fail
# rather than skip when a library is missing. A build configured without one skips its tests.
if(TOTALSIM_WITH_OSMESA AND TOTALSIM_WITH_EGL)
  target_compile_definitions(render_tests PRIVATE TOTALSIM_EXPECT_ALL_BACKENDS=1)
endif()
