# Fuzz targets (docs/RELIABILITY.md). Each target is one LLVMFuzzerTestOneInput over a parser.
#
# Default (any compiler, the CI build): each target is linked with replay_driver.cpp, and ctest
# replays its committed seed corpus and fixed-crash reproducers through it (fuzz_replay_<name>),
# and checks that every still-open reproducer in crashes/open/ still fails (fuzz_open_<name>).
#
# MITE_FUZZ_LIBFUZZER=ON (clang only; configure with
#   -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined"):
# the same targets are linked with libFuzzer instead, for real fuzzing; ctest then replays the
# corpus with -runs=0.
#
# MITE_FUZZ_SHORT=ON (the release preset: `make test` and CI): a ctest `fuzz_short` runs
# short_fuzz.sh, which makes a separate clang + libFuzzer configure under this build tree and
# fuzzes every target for a few seconds. It costs a clang build of the libraries the first time
# (about 7 CPU-minutes; see docs/RELIABILITY.md), so the option itself defaults to OFF.
option(MITE_FUZZ_LIBFUZZER "Link the fuzz targets with libFuzzer (clang) instead of the replay driver" OFF)
option(MITE_FUZZ_SHORT "Register the short libFuzzer pass (a separate clang build) as a ctest" OFF)
set(MITE_FUZZ_SHORT_SECONDS 8 CACHE STRING "Seconds of fuzzing per target in the short pass")

set(MITE_FUZZ_TARGET_NAMES "")

# mite_add_fuzz_target(NAME LIBS ...): fuzz_<NAME> from fuzz_<NAME>.cpp, corpus in <NAME>/corpus.
function(mite_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  foreach(lib ${ARG_LIBS})
    if(NOT TARGET ${lib})
      return()  # a partial build (MITE_SKIP_DIRS) without the library under test
    endif()
  endforeach()
  set(target fuzz_${name})
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${name})
  # Reproducers of fixed bugs (crashes/*) replay with the corpus; crashes/open/* are bugs not yet fixed.
  file(GLOB fixed_crashes LIST_DIRECTORIES false CONFIGURE_DEPENDS ${dir}/crashes/*)
  if(MITE_FUZZ_LIBFUZZER)
    add_executable(${target} fuzz_${name}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    # libFuzzer reads directories recursively and runs lone files one by one: corpus and
    # reproducers are two tests.
    add_test(NAME fuzz_replay_${name} COMMAND ${target} -runs=0 ${dir}/corpus)
    if(fixed_crashes)
      add_test(NAME fuzz_crashes_${name} COMMAND ${target} ${fixed_crashes})
      set_tests_properties(fuzz_crashes_${name} PROPERTIES TIMEOUT 120 LABELS fuzz)
    endif()
  else()
    add_executable(${target} fuzz_${name}.cpp replay_driver.cpp)
    add_test(NAME fuzz_replay_${name} COMMAND ${target} ${dir}/corpus ${fixed_crashes})
    if(EXISTS ${dir}/crashes/open)
      add_test(NAME fuzz_open_${name} COMMAND ${target} --expect-each-to-fail ${dir}/crashes/open)
      set_tests_properties(fuzz_open_${name} PROPERTIES TIMEOUT 120 LABELS fuzz)
    endif()
  endif()
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 120 LABELS fuzz)
  set(MITE_FUZZ_TARGET_NAMES ${MITE_FUZZ_TARGET_NAMES} ${name} PARENT_SCOPE)
endfunction()

mite_add_fuzz_target(scenario LIBS mite_scenarios)
mite_add_fuzz_target(override LIBS mite_scenarios)
mite_add_fuzz_target(safetensors LIBS mite_nn)
mite_add_fuzz_target(idx LIBS mite_classify)
mite_add_fuzz_target(cifar10 LIBS mite_classify)
mite_add_fuzz_target(kitti_poses LIBS mite_navigate)
mite_add_fuzz_target(kitti_calib LIBS mite_navigate)
mite_add_fuzz_target(image_header LIBS mite_render)

# All fuzz executables, for `cmake --build <dir> --target mite_fuzz_targets`.
list(TRANSFORM MITE_FUZZ_TARGET_NAMES PREPEND fuzz_ OUTPUT_VARIABLE fuzz_executables)
add_custom_target(mite_fuzz_targets DEPENDS ${fuzz_executables})

if(MITE_FUZZ_SHORT AND NOT MITE_FUZZ_LIBFUZZER)
  add_test(NAME fuzz_short
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/short_fuzz.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz-libfuzzer
                   ${MITE_FUZZ_SHORT_SECONDS})
  set_tests_properties(fuzz_short PROPERTIES TIMEOUT 1800 LABELS fuzz SKIP_RETURN_CODE 77)
endif()
