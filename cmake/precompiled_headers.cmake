# Precompiled headers: a build-time saving, not a change of behaviour. Most of mite's
# translation units parse the same heavy third-party headers (scenarios/config/config.hpp alone
# brings nlohmann/json, Eigen and OpenCV): parsing them took 4 of the 5.6 CPU-seconds of
# scenarios/run/output_dir.cpp. Each target with several C++ sources parses them once, into its
# own precompiled header, from the headers its link closure provides. Turn it off with
# -DMITE_PRECOMPILED_HEADERS=OFF to check that every file still includes what it uses.
option(MITE_PRECOMPILED_HEADERS "Precompile the heavy third-party headers once per target" ON)

# Targets with fewer C++ sources than this would spend more building the header than it saves.
set(MITE_PCH_MIN_SOURCES 3)

function(mite_targets_under dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    mite_targets_under(${sub} sub_targets)
    list(APPEND targets ${sub_targets})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

# The headers `target` precompiles (cmake/pch/): the standard library's heaviest, and each
# third-party library's main headers when that library is in the target's link closure.
function(mite_pch_headers target out)
  set(dir ${PROJECT_SOURCE_DIR}/cmake/pch)
  set(headers ${dir}/std.hpp)
  mite_link_closure(${target} closure)
  foreach(pair nlohmann_json::nlohmann_json=json Eigen3::Eigen=eigen opencv_core=opencv_core
               opencv_features2d=opencv_features2d GTest::gtest=gtest GTest::gmock=gmock benchmark::benchmark=benchmark)
    string(REPLACE "=" ";" pair "${pair}")
    list(GET pair 0 library)
    list(GET pair 1 header)
    if(library IN_LIST closure)
      list(APPEND headers ${dir}/${header}.hpp)
    endif()
  endforeach()
  set(${out} ${headers} PARENT_SCOPE)
endfunction()

function(mite_precompile_headers_everywhere)
  if(NOT MITE_PRECOMPILED_HEADERS)
    return()
  endif()
  mite_targets_under(${PROJECT_SOURCE_DIR} targets)
  foreach(target ${targets})
    get_target_property(type ${target} TYPE)
    if(NOT type MATCHES "^(STATIC_LIBRARY|EXECUTABLE|MODULE_LIBRARY|SHARED_LIBRARY)$")
      continue()
    endif()
    get_target_property(sources ${target} SOURCES)
    list(FILTER sources INCLUDE REGEX "\\.cpp$")
    list(LENGTH sources count)
    if(count LESS MITE_PCH_MIN_SOURCES)
      continue()
    endif()
    mite_pch_headers(${target} headers)
    target_precompile_headers(${target} PRIVATE ${headers})
    # ccache caches a compile that uses a GCC precompiled header only with -fpch-preprocess (and
    # sloppiness pch_defines,time_macros in its configuration); the option changes nothing else.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND "${CMAKE_CXX_COMPILER_LAUNCHER};$ENV{CMAKE_CXX_COMPILER_LAUNCHER}" MATCHES "ccache")
      target_compile_options(${target} PRIVATE -fpch-preprocess)
    endif()
  endforeach()
endfunction()
