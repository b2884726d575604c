# Tests of robots/.
mite_add_test(robots_tests
  SOURCES
    walker_test.cpp
    quadrotor_test.cpp
    rig_test.cpp
    imu_test.cpp
    altimeter_test.cpp
    radio_test.cpp
    shared_channel_test.cpp
    camera_mount_test.cpp
    devices_test.cpp
    goal_control_test.cpp
  LIBS mite_robots)

# Robots in mission control, through the runner's robot models (scenarios/run/robot_model.hpp)
# and the scenario key that selects it.
mite_add_test(robot_control_tests
  SOURCES mission_control_test.cpp control_config_test.cpp
  LIBS mite_scenarios)
