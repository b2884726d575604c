# mite_navigate: keypoint detectors (FAST, Dynamic Thresholding, Leaky-SLIPD), monocular visual
# odometry, trajectory metrics and KITTI odometry I/O. Plain images in, poses and op counts out.
add_library(mite_navigate
  dynamic_threshold.cpp
  fast_detector.cpp
  slipd.cpp
  slipd_mask_io.cpp
  slipd_training.cpp
  keypoint_detector.cpp
  pyramidal_lk.cpp
  relative_pose.cpp
  ground_plane.cpp
  visual_odometry.cpp
  inertial_odometry.cpp
  trajectory.cpp
  trajectory_metrics.cpp
  kitti_io.cpp
  view_correspondences.cpp
)
target_include_directories(mite_navigate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mite_navigate PUBLIC mite_kernel ${MITE_OPENCV_LIBS} Eigen3::Eigen PRIVATE mite_image_codecs)
