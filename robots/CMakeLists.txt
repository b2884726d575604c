# mite_robots: robot kinds (walker, quadrotor, rig), their sensors and devices. Depends on sim/
# only: robots count what they do (mechanical work, bits), energy/ prices it.
add_library(mite_robots
  oscillator.cpp
  walker.cpp
  pid.cpp
  flight_controller.cpp
  quadrotor_airframe.cpp
  quadrotor.cpp
  waypoint_path.cpp
  goal_control.cpp
  bump_counter.cpp
  rig.cpp
  imu.cpp
  altimeter.cpp
  camera_mount.cpp
  radio.cpp
  shared_channel.cpp
  devices.cpp
)
target_link_libraries(mite_robots PUBLIC mite_world)
