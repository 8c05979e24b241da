# srw_collision: clearance and collision checking (FCL geometry, exact
# closed-form capsule routines, broad phase, motion check), target files.
# Depends on srw_core only; core knows nothing of it.
find_package(fcl CONFIG REQUIRED)

add_library(srw_collision
  geometry.cpp
  collision_model.cpp
  clearance.cpp
  motion_check.cpp
  target_file.cpp
  trajectory_clearance.cpp
)
target_include_directories(srw_collision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(srw_collision PUBLIC srw_core fcl PRIVATE srw_warnings)
# FCL's pkg-config flags carry -std=c++11; our targets set their own standard.
set_target_properties(srw_collision PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_features(srw_collision PUBLIC cxx_std_17)
