# Sweeps and HTML reports, exercised through the mite binary the way a user runs them.
mite_add_test(test_sweep
  SOURCES test_sweep_runs.cpp test_sweep_malformed.cpp test_report_html.cpp test_html_in_chromium.cpp test_sweep_commands.cpp test_sweep_outputs.cpp sweep_test_support.cpp
  LIBS mite_sweep mite_learn mite_kitti_vo mite_scenarios mite_test_support nlohmann_json::nlohmann_json)
add_dependencies(test_sweep mite)
if(MITE_WITH_MPI)
  # The 2-rank comparison runs only where mite was built with MPI.
  target_compile_definitions(test_sweep PRIVATE MITE_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
