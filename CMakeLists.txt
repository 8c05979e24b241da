cmake_minimum_required(VERSION 3.22)
project(space_robot_workbench VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Some dependencies' exported flags inject older -std= values (see
# shared dependency notes); every target of ours sets its own standard.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SRW_BUILD_TESTS "Build the test suite" ON)
option(SRW_BUILD_BENCHMARKS "Build the benchmarks" ON)
# `make sanitize`: the whole suite under AddressSanitizer + UndefinedBehaviorSanitizer.
option(SRW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# `make fuzz`: the libFuzzer targets of fuzz/ (clang only; implies the sanitizers).
option(SRW_FUZZ "Build the libFuzzer targets (fuzz/, needs clang)" OFF)
if(SRW_SANITIZE OR SRW_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen stops trusting glibc's 16-byte malloc alignment and
  # allocates through its own offsetting allocator, while libompl (built
  # without ASan) uses malloc/free. Eigen's inline templates are shared across
  # the two (the dynamic linker binds OMPL's JacobiSVD<MatrixXd>::allocate to
  # ours), so OMPL's ProjectionMatrix::ComputeRandom freed our block with
  # free(): ASan "bad-free" in the planner tests. Eigen needs 16 bytes here
  # (no -march, SSE2 only) and ASan's malloc gives them on x86-64 (checked:
  # 0 of 4999 blocks were not), so both sides can use malloc/free.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(SRW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SRW_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(nlohmann_json REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
# urdfdom (Debian: liburdfdom-dev) ships only a CMake config; it finds its
# own dependencies (urdfdom_headers, console_bridge, tinyxml) and defines
# imported targets urdfdom::urdfdom_model etc.
find_package(urdfdom REQUIRED CONFIG)
if(NOT TARGET urdfdom::urdfdom_model)
  message(FATAL_ERROR "urdfdom found at ${urdfdom_DIR} but without the urdfdom::urdfdom_model target")
endif()
find_program(SRW_CHECK_URDF check_urdf)  # liburdfdom-tools; the export tests run it when present

# MuJoCo is a cross-check only: tests and benchmarks, never libraries or apps.
# Without it the cross-checks are not built; on CI (CI=true, as .ci/run sets)
# that is an error, so a machine that lost the package cannot pass quietly.
option(SRW_REQUIRE_MUJOCO "Fail the configuration when MuJoCo (the cross-check) is missing" OFF)
set(srw_mujoco_required ${SRW_REQUIRE_MUJOCO})
if("$ENV{CI}" MATCHES "^([Tt][Rr][Uu][Ee]|1|[Yy][Ee][Ss]|[Oo][Nn])$")
  set(srw_mujoco_required ON)  # read at every configure, not cached
endif()
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  set(SRW_HAVE_MUJOCO ON)
  add_library(srw_mujoco INTERFACE)
  target_include_directories(srw_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(srw_mujoco INTERFACE ${MUJOCO_LIBRARY})
  message(STATUS "MuJoCo found: cross-check tests and benchmarks enabled")
elseif(srw_mujoco_required AND SRW_BUILD_TESTS)
  message(FATAL_ERROR "MuJoCo not found (libmujoco-dev: .ci/install-deps installs it), and the "
                      "MuJoCo cross-checks are required here (SRW_REQUIRE_MUJOCO, on when CI=true)")
else()
  set(SRW_HAVE_MUJOCO OFF)
  message(WARNING "MuJoCo not found: the MuJoCo cross-checks are NOT built; ctest reports each "
                  "as skipped. Install libmujoco-dev (.ci/install-deps) to run them.")
endif()

# Warnings for our own code only.
add_library(srw_warnings INTERFACE)
target_compile_options(srw_warnings INTERFACE -Wall -Wextra -Wpedantic)

set(SRW_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_subdirectory(core)
add_subdirectory(collision)
add_subdirectory(control)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/control/tuning/CMakeLists.txt)
  add_subdirectory(control/tuning)  # srw_tuning: gain tuning (NLopt) on the executor
endif()
add_subdirectory(planning)
add_subdirectory(campaign)  # srw_campaign: Monte-Carlo campaigns (planning + control)
add_subdirectory(view)      # srw_view: the HTML 3D view (core + collision only)
add_subdirectory(apps)

if(SRW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SRW_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(SRW_FUZZ)
  add_subdirectory(fuzz)
endif()
