# Sweeps and HTML reports, exercised through the mite binary the way a user runs them.
mite_add_test(test_sweep
  SOURCES sweep_runs_test.cpp sweep_malformed_test.cpp report_html_test.cpp html_in_chromium_test.cpp sweep_commands_test.cpp sweep_outputs_test.cpp sweep_test_support.cpp
  LIBS mite_sweep mite_learn mite_kitti_vo mite_scenarios mite_test_support nlohmann_json::nlohmann_json)
add_dependencies(test_sweep mite)
if(MITE_WITH_MPI)
  # The 2-rank comparison runs only where mite was built with MPI.
  target_compile_definitions(test_sweep PRIVATE MITE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
