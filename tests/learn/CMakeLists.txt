mite_add_test(test_learn
  SOURCES learn_scenario_test.cpp learn_run_test.cpp learn_cli_test.cpp
  LIBS mite_learn mite_test_support)
add_dependencies(test_learn mite)
