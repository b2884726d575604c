# One GoogleTest executable per folder of the product; each folder's CMakeLists defines its own.
# mite_add_test(NAME SOURCES... LIBS ... [LABELS ...]) builds a GoogleTest executable and
# registers its tests, with the given ctest labels (e.g. asan-ci, the sanitizer subset CI runs).
function(mite_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    MITE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MITE_BINARY="$<TARGET_FILE:mite>")
  # The tests' own code at -O1: it drives the product's libraries and binary, which keep the
  # release -O3 (results do not depend on it: no FP contraction, no fast-math), and -O1 compiles
  # in about 70 % of the time of -O3 (tests/hardening/soak_test.cpp: 6.5 s against 9.2 s).
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS "${ARG_LABELS}")
endfunction()

add_subdirectory(support)
mite_add_module(sim)
mite_add_module(scenarios)
mite_add_module(energy)
mite_add_module(robots)
mite_add_module(render)
mite_add_module(nn)
mite_add_module(classify)
mite_add_module(navigate)
mite_add_module(locomote)
mite_add_module(estimate)
mite_add_module(explore)
mite_add_module(fuzz)
mite_add_module(hardening)
add_subdirectory(learn)
add_subdirectory(sweep)
if(TARGET mite_train)
  add_subdirectory(train)
endif()
