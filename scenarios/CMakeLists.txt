# mite_scenarios: the application layer's core, in parts (the layout: ../shared/DESIGN.md):
#   config/  JSON loading and validation: file -> JSON -> overrides -> ScenarioConfig
#   run/     the event loop and run state, scene builder, robot model, outputs
#   tasks/   the task kinds and the placement machinery they share
#   report/  report.json's builders, report.html, SVG plots, the HTML page, the training view

# The task kinds, one file each (docs/TASKS.md "Adding a task kind"): tasks/KIND.cpp defines
# task_kind_KIND(). This list is their registration, in the order a scenario's "kind" lists them.
set(MITE_TASK_KINDS workload visual_odometry classify mission estimator)

set(task_kinds_inc "")
set(task_kind_sources "")
foreach(kind ${MITE_TASK_KINDS})
  string(APPEND task_kinds_inc "MITE_TASK_KIND(${kind})\n")
  list(APPEND task_kind_sources tasks/${kind}.cpp)
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/include/scenarios/task_kinds.inc CONTENT "${task_kinds_inc}")

add_library(mite_scenarios
  config/json_reader.cpp
  config/input_files.cpp
  config/load.cpp
  config/read_world.cpp
  config/read_outputs.cpp
  config/read_energy.cpp
  config/read_tasks.cpp
  config/read_robots.cpp
  config/read_camera.cpp
  config/read_cards.cpp
  run/scene_builder.cpp
  run/robot_model.cpp
  run/output_files.cpp
  run/output_dir.cpp
  run/kitti_export.cpp
  run/run_state.cpp
  run/frame_outputs.cpp
  run/runner.cpp
  run/snapshot.cpp
  run/world_steps.cpp
  run/run_outputs.cpp
  run/stage_profile.cpp
  tasks/placement_task.cpp
  tasks/numeric_guards.cpp
  tasks/vo_metrics.cpp
  tasks/task_kinds.cpp
  tasks/mission_config.cpp
  tasks/mission_geometry.cpp
  tasks/mission_estimate.cpp
  tasks/mission_report.cpp
  ${task_kind_sources}
  report/report_json.cpp
  report/training_view.cpp
  report/html_page.cpp
  report/svg_plots.cpp
  report/report_inputs.cpp
  report/report_html.cpp
  report/mission_html.cpp
  report/report_results_html.cpp
  report/report_command.cpp
  cli/seed_option.cpp
  cli/progress.cpp
  cli/stop_signals.cpp
)
target_include_directories(mite_scenarios PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(mite_scenarios PUBLIC mite_world mite_energy mite_robots mite_render mite_navigate mite_estimate mite_explore mite_classify nlohmann_json::nlohmann_json CLI11::CLI11 ${MITE_OPENCV_LIBS} PRIVATE mite_image_codecs)

# The CLI (cli/): main.cpp, cli.cpp and the scenario commands, over mite_scenarios and the
# command modules.
add_executable(mite cli/main.cpp cli/cli.cpp cli/run_commands.cpp)
target_link_libraries(mite PRIVATE mite_scenarios mite_classify CLI11::CLI11 ${MITE_OPENCV_LIBS})
# Command modules: each folder builds mite_<module> (over mite_scenarios) and registers its
# subcommands in cli/cli.cpp.
foreach(module sweep learn train kitti_vo)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND NOT module IN_LIST MITE_SKIP_DIRS)
    add_subdirectory(${module})
    target_link_libraries(mite PRIVATE mite_${module})
  endif()
endforeach()
# The binary lives at build/<preset>/mite.
set_target_properties(mite PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
