# The pytest suite of the Python module (python/), run by ctest with the module of this tree.
# pytest exits 5 when it collects no test: ctest counts that as a failure, never a silent pass.
add_test(NAME python.pytest
         COMMAND ${CMAKE_COMMAND} -E env
                 PYTHONPATH=$<TARGET_FILE_DIR:totalsim_python>
                 TOTALSIM_CLI=$<TARGET_FILE:totalsim>
                 TOTALSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 PYTHONDONTWRITEBYTECODE=1
                 ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES LABELS "python;cli" TIMEOUT 120)
