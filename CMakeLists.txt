cmake_minimum_required(VERSION 3.25)
project(mite VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MITE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MITE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MITE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The `mite` Python module (python/): not under the sanitizers, whose runtime a Python process
# would have to preload.
if(MITE_SANITIZE)
  set(mite_python_default OFF)
else()
  set(mite_python_default ON)
endif()
option(MITE_BUILD_PYTHON "Build the mite Python module (pybind11) and its pytest suite" ${mite_python_default})
# The Python module is a shared object that links mite's static libraries, so they are compiled
# as position-independent code (the default PIE code cannot go into a shared object).
if(MITE_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Determinism: no fused multiply-add contraction, no fast-math, on every target.
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math)
if(MITE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d video calib3d imgcodecs)
# What mite's libraries and binaries link: everything but imgcodecs, which only the image-file
# module loaded on first use links (render/image_codecs.hpp: 139 libraries, 0.15-0.3 s of start-up).
set(MITE_OPENCV_LIBS opencv_core opencv_imgproc opencv_features2d opencv_video opencv_calib3d)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# One place for the version and build description compiled into the binary and reports.
configure_file(sim/build_info.hpp.in ${CMAKE_BINARY_DIR}/generated/mite/build_info.hpp @ONLY)

# For partial development builds only: folders (by their last name: nn, render, ...) to leave
# out of the configure, together with their tests and benchmarks. Empty for real builds.
set(MITE_SKIP_DIRS "" CACHE STRING "Folders left out of a partial development build")
function(mite_add_module dir)
  get_filename_component(module ${dir} NAME)
  if(NOT module IN_LIST MITE_SKIP_DIRS)
    add_subdirectory(${dir})
  endif()
endfunction()

mite_add_module(sim)
mite_add_module(energy)
mite_add_module(robots)
mite_add_module(render)
mite_add_module(autonomy/nn)
mite_add_module(autonomy/classify)
mite_add_module(autonomy/navigate)
mite_add_module(autonomy/locomote)
mite_add_module(autonomy/estimate)
mite_add_module(autonomy/explore)
mite_add_module(scenarios)

# The autonomy libraries take plain inputs and link the kernel (mite_kernel), never the ODE world
# (../shared/DESIGN.md). Checked here, on every configure, over each target's whole link closure:
# a dependency that brings ODE back fails the build before anything compiles.
function(mite_link_closure target out)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue item)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
    if(item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${item})
    if(TARGET ${item})
      get_target_property(libs ${item} LINK_LIBRARIES)
      get_target_property(interface_libs ${item} INTERFACE_LINK_LIBRARIES)
      foreach(lib IN LISTS libs interface_libs)
        if(lib AND NOT lib MATCHES "-NOTFOUND$")
          list(APPEND queue ${lib})
        endif()
      endforeach()
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
foreach(target mite_kernel mite_nn mite_classify mite_navigate mite_locomote mite_explore mite_energy mite_render)
  if(TARGET ${target})
    mite_link_closure(${target} closure)
    foreach(physics mite_world PkgConfig::ODE)
      if(physics IN_LIST closure)
        message(FATAL_ERROR "${target} links ${physics}: only robots/ and scenarios/ may use the ODE world")
      endif()
    endforeach()
  endif()
endforeach()

if(MITE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(MITE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
# After the tests: its pytest suite is registered with ctest when MITE_BUILD_TESTS is on.
if(MITE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Last, once every target exists: each target's precompiled header (cmake/precompiled_headers.cmake).
include(cmake/precompiled_headers.cmake)
mite_precompile_headers_everywhere()
