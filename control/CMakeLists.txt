# srw_control: the paper's Lyapunov tracking law, its control model, the
# reference trajectories and their file format, scenario files and the
# closed-loop executor engine (no file output: apps/srexec writes files).
add_library(srw_control
  control_coordinates.cpp
  control_model.cpp
  tracking_law.cpp
  reference.cpp
  command_shaping.cpp
  simulation.cpp
  closed_loop_stepper.cpp
  run_monitor.cpp
  scenario.cpp
  execution_report.cpp
  cooperative_detumble.cpp
  capture_detumble.cpp
  capture_scenario.cpp
)
target_include_directories(srw_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(srw_control PUBLIC srw_core nlohmann_json::nlohmann_json PRIVATE srw_warnings)
target_compile_features(srw_control PUBLIC cxx_std_17)
