# Tests of autonomy/explore/: plain grids, poses and pixel boxes, no world or renderer.
mite_add_test(test_explore
  SOURCES
    grid_map_test.cpp
  LIBS mite_explore)
