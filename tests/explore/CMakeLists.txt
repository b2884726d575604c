# Tests of autonomy/explore/: plain grids, poses and pixel boxes, no world or renderer.
mite_add_test(test_explore
  SOURCES
    grid_map_test.cpp
    planner_test.cpp
    frontier_test.cpp
    coverage_test.cpp
    card_locator_test.cpp
    target_finder_test.cpp
    energy_return_test.cpp
  LIBS mite_explore)
