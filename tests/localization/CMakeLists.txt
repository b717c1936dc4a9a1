totalsim_tests_in_directory(DEPS totalsim_localization)
# The localizer's soak and consistency tests simulate an hour of bearings in the test code
# itself: at -O0 under the sanitizers the soak took 30 s instead of 4 s. Compiled on its own
# (out of the unity batches) at -O1.
set_source_files_properties(beacon_localizer_test.cpp PROPERTIES COMPILE_OPTIONS -O1
                            SKIP_UNITY_BUILD_INCLUSION ON)
