# mite_sweep: the `mite sweep` and `mite report` commands. Sweeps expand a base scenario over
# axes of --set overrides and seeds, run each combination as its own `mite run` process and
# aggregate the results; reports turn a run's report.json and CSVs into a self-contained HTML page.
add_library(mite_sweep
  sweep_spec.cpp
  run_plan.cpp
  results_log.cpp
  run_pool.cpp
  summary.cpp
  summary_html.cpp
  expected_results.cpp
  sweep_runner.cpp
  commands.cpp
)
target_link_libraries(mite_sweep PUBLIC mite_scenarios CLI11::CLI11 nlohmann_json::nlohmann_json)

# Scale-out: `mpirun -n N mite sweep ...` shares the runs across ranks (docs/SCALING.md). On by
# default when an MPI implementation (Debian: libopenmpi-dev) is found.
find_package(MPI QUIET COMPONENTS CXX)
option(MITE_WITH_MPI "Share sweep runs across MPI ranks (mpirun -n N mite sweep ...)" ${MPI_CXX_FOUND})
if(MITE_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_sources(mite_sweep PRIVATE mpi_sweep.cpp)
  target_compile_definitions(mite_sweep PUBLIC MITE_WITH_MPI)
  target_link_libraries(mite_sweep PRIVATE MPI::MPI_CXX)
endif()
