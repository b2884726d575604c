add_library(mite_sim
  time.cpp
  random.cpp
  normal_ziggurat.cpp
  event_queue.cpp
  trace.cpp
  output_file.cpp
  sha256.cpp
  bounded_file.cpp
  printable.cpp
  world.cpp
)
target_include_directories(mite_sim PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(mite_sim PUBLIC Eigen3::Eigen PkgConfig::ODE)
