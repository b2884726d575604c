# mite_render: offscreen OSMesa rendering of plain Scene descriptions, the pinhole camera,
# sensor noise and image I/O (see docs/RENDERING.md).
add_library(mite_render
  problems.cpp
  image.cpp
  camera.cpp
  scene.cpp
  context.cpp
  meshes.cpp
  texture_upload.cpp
  renderer.cpp
  label_stats.cpp
  coverage_bound.cpp
  textures.cpp
  noise.cpp
  exposure.cpp
  demo_scene.cpp
)
target_include_directories(mite_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mite_render
  PUBLIC mite_sim Eigen3::Eigen
  PRIVATE PkgConfig::OSMESA ${OpenCV_LIBS})

# Renders the demo world and prints the driver and frame hashes: the determinism experiment of
# docs/RENDERING.md runs it under different rasteriser settings.
add_executable(mite-render-probe probe_main.cpp)
target_link_libraries(mite-render-probe PRIVATE mite_render)
