# Tests of render/.
mite_add_test(render_tests
  SOURCES camera_test.cpp scene_test.cpp labels_test.cpp noise_test.cpp image_test.cpp textures_test.cpp process_test.cpp corners_test.cpp exposure_test.cpp coverage_bound_test.cpp view_bounds_test.cpp
  LIBS mite_render ${MITE_OPENCV_LIBS})
# The cross-process determinism test runs the probe in separate processes.
add_dependencies(render_tests mite-render-probe)
target_compile_definitions(render_tests PRIVATE MITE_RENDER_PROBE="$<TARGET_FILE:mite-render-probe>")
