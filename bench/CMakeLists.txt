# Google Benchmark programs; numbers go to docs/PERFORMANCE.md with the command that made them.
function(mite_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE MITE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# One file per product folder, so each module's benchmarks are declared beside each other.
foreach(module sim energy robots render nn classify navigate locomote explore scenarios sweep)
  if(NOT module IN_LIST MITE_SKIP_DIRS)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake OPTIONAL)
  endif()
endforeach()
