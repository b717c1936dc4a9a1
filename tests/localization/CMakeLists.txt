totalsim_tests_in_directory(DEPS totalsim_localization)
# The localizer's soak and consistency tests simulate an hour of bearings in the test code
# itself: at -O0 under the sanitizers the soak took 30 s instead of 4 s.
target_compile_options(localization_beacon_localizer_test PRIVATE -O1)
