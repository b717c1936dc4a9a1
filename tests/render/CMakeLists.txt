# Renderer tests: pixels at projected positions, determinism, empty environment, repeated
# context creation, PNG round trip. Small pictures keep the suite fast.
totalsim_tests_in_directory(DEPS totalsim_render)
