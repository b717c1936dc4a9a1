# Benchmarks are Google Benchmark programs in their own folder, never timed unit tests.
# Not built under the sanitizer preset.
foreach(component localization sim scenarios render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
