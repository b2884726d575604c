add_library(mite_scenarios
  json_reader.cpp
  input_files.cpp
  load.cpp
  read_energy.cpp
  read_robots.cpp
  read_render.cpp
  read_cards.cpp
  scene_builder.cpp
  robot_model.cpp
  placement_task.cpp
  output_files.cpp
  output_dir.cpp
  seed_option.cpp
  progress.cpp
  training_view.cpp
  kitti_export.cpp
  numeric_guards.cpp
  vo_metrics.cpp
  runner.cpp
  stage_profile.cpp
)
target_link_libraries(mite_scenarios PUBLIC mite_sim mite_energy mite_robots mite_render mite_navigate mite_classify nlohmann_json::nlohmann_json ${MITE_OPENCV_LIBS} PRIVATE mite_image_codecs)

# The CLI: main.cpp and cli.cpp, over mite_scenarios and the command modules.
add_executable(mite main.cpp cli.cpp)
target_link_libraries(mite PRIVATE mite_scenarios mite_classify CLI11::CLI11 ${MITE_OPENCV_LIBS})
# Command modules: each folder builds mite_<module> (over mite_scenarios) and registers its
# subcommands in cli.cpp.
foreach(module sweep learn keypoints kitti_vo)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND NOT module IN_LIST MITE_SKIP_DIRS)
    add_subdirectory(${module})
    target_link_libraries(mite PRIVATE mite_${module})
  endif()
endforeach()
# The binary lives at build/<preset>/mite.
set_target_properties(mite PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
