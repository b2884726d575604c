mite_add_test(test_scenarios
  SOURCES test_load.cpp test_malformed.cpp test_cli.cpp test_cli_eval.cpp test_kitti_vo.cpp test_golden.cpp test_energy_run.cpp test_robot_runs.cpp test_navigation_run.cpp test_classify_run.cpp test_explore.cpp test_progress.cpp test_shared_channel_run.cpp test_task_accounting.cpp
  LIBS mite_scenarios mite_test_support nlohmann_json::nlohmann_json)
target_compile_definitions(test_scenarios PRIVATE MITE_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
add_dependencies(test_scenarios mite)
