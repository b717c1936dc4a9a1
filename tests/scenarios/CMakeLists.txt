# In-process tests of the scenario loader, the runner and the run-directory writers.
totalsim_tests_in_directory(DEPS totalsim_scenarios)
