# mite_explore: deciding where to go (coverage map, exploration policy, grid path planning, card
# localisation and confirmation, energy-aware return). Plain data in and out, op counts beside
# every result; Eigen and the kernel only, never the physics world (checked at configure time).
add_library(mite_explore
  grid_map.cpp
  grid_search.cpp
  planner.cpp
  frontier.cpp
  coverage.cpp
  card_locator.cpp
  target_finder.cpp
  energy_return.cpp
)
target_include_directories(mite_explore PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mite_explore PUBLIC mite_kernel Eigen3::Eigen)
