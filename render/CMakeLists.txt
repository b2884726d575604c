# mite_render: offscreen OSMesa rendering of plain Scene descriptions, the pinhole camera,
# sensor noise and image I/O (see docs/RENDERING.md).
add_library(mite_render
  image.cpp
  camera.cpp
  scene.cpp
  context.cpp
  meshes.cpp
  texture_upload.cpp
  renderer.cpp
  draw_shapes.cpp
  label_stats.cpp
  coverage_bound.cpp
  textures.cpp
  noise.cpp
  exposure.cpp
  demo_scene.cpp
)
target_include_directories(mite_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mite_render
  PUBLIC mite_kernel Eigen3::Eigen
  PRIVATE PkgConfig::OSMESA ${MITE_OPENCV_LIBS} mite_image_codecs)

# Image files through a module loaded on first use (image_codecs.hpp says why): the module is
# the only target that links OpenCV's imgcodecs; the loader finds it by its build path.
add_library(mite_image_codecs_module MODULE image_codecs_module.cpp)
target_link_libraries(mite_image_codecs_module PRIVATE opencv_imgcodecs opencv_core)
set_target_properties(mite_image_codecs_module PROPERTIES CXX_VISIBILITY_PRESET hidden)
# The PNG header check (image_header.hpp) goes with the codecs: every reader of image files
# (render, navigate's KITTI frames) links this library, and it needs only sim.
add_library(mite_image_codecs STATIC image_codecs.cpp image_header.cpp)
target_include_directories(mite_image_codecs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mite_image_codecs PUBLIC opencv_core mite_kernel PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(mite_image_codecs PRIVATE MITE_IMAGE_CODECS_MODULE="$<TARGET_FILE:mite_image_codecs_module>")
add_dependencies(mite_image_codecs mite_image_codecs_module)

# Renders the demo world and prints the driver and frame hashes: the determinism experiment of
# docs/RENDERING.md runs it under different rasteriser settings.
add_executable(mite-render-probe probe_main.cpp)
target_link_libraries(mite-render-probe PRIVATE mite_render)
