# One library per layer; each links only the layers below it (docs/architecture.md).
function(stepaside_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE stepaside_warnings)
endfunction()

add_subdirectory(core)
add_subdirectory(formats)
add_subdirectory(sim)
# The algorithms: each sees only core (and the layers below it in this list).
add_subdirectory(lio)
add_subdirectory(perception)
add_subdirectory(prediction)
add_subdirectory(planning)
add_subdirectory(behavior)
add_subdirectory(pipeline)
add_subdirectory(eval)
