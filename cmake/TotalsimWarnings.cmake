# totalsim_warnings: an interface target that carries the project's warning flags.
# Link it PRIVATE to every target of ours; third-party headers come in as -isystem.
add_library(totalsim_warnings INTERFACE)
target_compile_options(totalsim_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual
  -Wnull-dereference -Wformat=2 -Wimplicit-fallthrough)
if(TOTALSIM_WERROR)
  target_compile_options(totalsim_warnings INTERFACE -Werror)
endif()

# totalsim_component(name SOURCES ... DEPS ... PRIVATE_DEPS ...): one library per component
# folder. Layering is enforced by the include path: a component exposes only its own folder
# (through build/include/<name>/<folder>, a link to the source folder), so a file can include
# another component's header only when its target links that component. The allowed edges are
# the README's "What is where" table; tests/core/include_layering_test.cpp checks every
# #include of the tree against it.
function(totalsim_component name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  file(RELATIVE_PATH _folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set(_root ${PROJECT_BINARY_DIR}/include/${name})
  get_filename_component(_parent ${_root}/${_folder} DIRECTORY)
  file(MAKE_DIRECTORY ${_parent})
  if(NOT EXISTS ${_root}/${_folder})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${_root}/${_folder} SYMBOLIC)
  endif()
  target_include_directories(${name} PUBLIC ${_root})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE totalsim_warnings ${ARG_PRIVATE_DEPS})
  # Unity batches (TOTALSIM_UNITY_BUILD): the headers (Eigen, yaml-cpp, JSON, the project's
  # own) are parsed once per batch instead of once per file. A source with its own
  # COMPILE_OPTIONS (an optimization level) is compiled alone; so is one marked
  # SKIP_UNITY_BUILD_INCLUSION (ToTal's target clones, the GL back ends).
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${TOTALSIM_UNITY_BUILD}
                        UNITY_BUILD_BATCH_SIZE ${TOTALSIM_UNITY_BATCH})
endfunction()
