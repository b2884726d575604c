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
mite_add_module(scenarios)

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
