mite_add_test(test_scenarios
  SOURCES load_test.cpp malformed_test.cpp cli_test.cpp cli_eval_test.cpp kitti_vo_test.cpp golden_test.cpp energy_run_test.cpp robot_runs_test.cpp navigation_run_test.cpp classify_run_test.cpp explore_test.cpp mission_config_test.cpp mission_report_test.cpp rig_clearance_test.cpp mission_run_test.cpp mission_quadrotor_test.cpp mission_swarm_test.cpp estimator_task_test.cpp progress_test.cpp shared_channel_run_test.cpp task_accounting_test.cpp
  LIBS mite_scenarios mite_test_support nlohmann_json::nlohmann_json)
target_compile_definitions(test_scenarios PRIVATE MITE_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
add_dependencies(test_scenarios mite)
