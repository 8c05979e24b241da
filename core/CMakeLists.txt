# srw_core: the robot model and its dynamics. Knows nothing of planning,
# control or collision checking.
add_library(srw_core
  model.cpp
  kinematics.cpp
  dynamics.cpp
  free_body.cpp
  closed_chain.cpp
  rotation.cpp
  integrators.cpp
  free_floating.cpp
  base_motion.cpp
  state_file.cpp
  output_file.cpp
  model_export.cpp
  joint_trajectory.cpp
  csv_table.cpp
  yaml_field.cpp
  robot_file.cpp
  robot_file_export.cpp
  urdf_import.cpp
)
target_include_directories(srw_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(srw_core PUBLIC Eigen3::Eigen yaml-cpp PRIVATE srw_warnings urdfdom::urdfdom_model)
target_compile_features(srw_core PUBLIC cxx_std_17)
