# srw_planning: capture planning from a target pose file (issue 5): target
# files with handles, inverse kinematics of the grasps, the free-floating base
# relations, the OMPL stage (joint space of all arms) and the Ipopt refinement.
# Depends on srw_core (dynamics, the trajectory file format) and
# srw_collision (validity, clearance).
find_package(ompl CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(srw_planning
  capture_target.cpp
  capture_start.cpp
  joint_path.cpp
  configuration_checker.cpp
  inverse_kinematics.cpp
  grasp_set.cpp
  sampling_planner.cpp
  trajectory_problem.cpp
  trajectory_terms.cpp
  trajectory_optimizer.cpp
  trajectory_figures.cpp
  execution_check.cpp
  capture_stages.cpp
  capture_planner.cpp
  plan_report.cpp
  plan_cost.cpp
)
target_include_directories(srw_planning PUBLIC ${PROJECT_SOURCE_DIR})
# OMPL's include list also names /usr/include, which must not become a
# system directory (it breaks #include_next in the C++ library): only OMPL's
# own directory, as system headers (warnings of ours only).
target_include_directories(srw_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
# Ipopt's headers: -DHAVE_CSTDDEF from pkg-config; system headers, or they
# bring ~90 unused-parameter warnings.
get_target_property(_srw_ipopt_includes PkgConfig::IPOPT INTERFACE_INCLUDE_DIRECTORIES)
set_target_properties(PkgConfig::IPOPT PROPERTIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_srw_ipopt_includes}")
target_link_libraries(srw_planning
  PUBLIC srw_core srw_collision srw_control
  PRIVATE ${OMPL_LIBRARIES} PkgConfig::IPOPT srw_warnings)
# ompl.pc and FCL's flags inject older -std= values; our targets set their own.
set_target_properties(srw_planning PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_features(srw_planning PUBLIC cxx_std_17)
