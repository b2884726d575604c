# mite_estimate: the robot's state estimate between task results (IMU propagation corrected by
# delayed pose measurements, with replay). Plain data in, state and op counts out.
add_library(mite_estimate state_estimator.cpp)
target_include_directories(mite_estimate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mite_estimate PUBLIC mite_navigate mite_kernel Eigen3::Eigen)
