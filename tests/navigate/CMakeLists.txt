# Tests of autonomy/navigate/. synthetic_scene.cpp ray-casts textured rooms with exact ground
# truth, so these tests do not depend on render/.
add_library(mite_navigate_testing STATIC synthetic_scene.cpp slipd_room_training.cpp)
target_link_libraries(mite_navigate_testing PUBLIC mite_navigate)

mite_add_test(navigate_tests
  SOURCES
    detector_test.cpp
    slipd_test.cpp
    relative_pose_test.cpp
    ground_plane_test.cpp
    visual_odometry_test.cpp
    pyramidal_lk_test.cpp
    trajectory_metrics_test.cpp
    kitti_io_test.cpp
    view_correspondences_test.cpp
    inertial_odometry_test.cpp
  LIBS mite_navigate_testing mite_navigate)
