# The kernel (mite_kernel): simulated time, the event queue, named random streams, the trace and
# its hash, validation problems and the guarded file input/output every reader and writer uses.
# It needs Eigen only, so the autonomy libraries link it without the physics engine.
add_library(mite_kernel
  time.cpp
  random.cpp
  normal_ziggurat.cpp
  event_queue.cpp
  trace.cpp
  output_file.cpp
  sha256.cpp
  bounded_file.cpp
  printable.cpp
  problems.cpp
  op_counts.cpp
  device_params.cpp
)
target_include_directories(mite_kernel PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(mite_kernel PUBLIC Eigen3::Eigen)

# The ODE world beside it (mite_world): bodies, contacts and stepping, for robots/ and the
# application layer.
add_library(mite_world world.cpp)
target_link_libraries(mite_world PUBLIC mite_kernel PkgConfig::ODE)
