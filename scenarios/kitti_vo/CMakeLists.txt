# mite_kitti_vo: `mite vo`, the visual odometry of a scenario's VO task on a KITTI odometry
# sequence from disk, with the camera's noise models added to its frames.
add_library(mite_kitti_vo
  kitti_vo_config.cpp
  kitti_vo_run.cpp
  kitti_vo_commands.cpp
)
target_link_libraries(mite_kitti_vo PUBLIC mite_scenarios mite_learn mite_navigate mite_render mite_energy CLI11::CLI11)
