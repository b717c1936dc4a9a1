# In-process tests of the scenario loader, the runner and the run-directory writers.
totalsim_tests_in_directory(DEPS totalsim_scenarios)
# The scenario files of scenarios/tests/ and the default scenario, run whole (label scenario).
totalsim_test(scenarios_scenario_files SOURCES scenario_files.cpp DEPS totalsim_scenarios
              LABELS scenario)
