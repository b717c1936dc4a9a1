# totalsim_warnings: an interface target that carries the project's warning flags.
# Link it PRIVATE to every target of ours; third-party headers come in as -isystem.
add_library(totalsim_warnings INTERFACE)
target_compile_options(totalsim_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual
  -Wnull-dereference -Wformat=2 -Wimplicit-fallthrough)
if(TOTALSIM_WERROR)
  target_compile_options(totalsim_warnings INTERFACE -Werror)
endif()

# totalsim_component(name SOURCES ... DEPS ...): one library per component folder.
function(totalsim_component name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE totalsim_warnings ${ARG_PRIVATE_DEPS})
endfunction()
