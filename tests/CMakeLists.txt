# Tests mirror the source folders. Every tests/<folder>/test_*.cpp is one
# GoogleTest executable linked to that folder's library; files named
# test_mujoco_*.cpp are cross-checks against MuJoCo, built only when it is
# installed; without it each becomes a ctest entry that reports itself
# skipped (and CI refuses to configure: SRW_REQUIRE_MUJOCO).
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_library(srw_test_support INTERFACE)
target_include_directories(srw_test_support INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(srw_test_support INTERFACE
  SRW_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  SRW_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  SRW_APPS_DIR="${PROJECT_BINARY_DIR}/apps"
  SRW_CHECK_URDF="$<$<BOOL:${SRW_CHECK_URDF}>:${SRW_CHECK_URDF}>")
target_link_libraries(srw_test_support INTERFACE GTest::gtest_main)
if(SRW_SANITIZE)
  # tests/support/wall_time.hpp: wall-clock budgets scale in this build.
  target_compile_definitions(srw_test_support INTERFACE SRW_SANITIZED_BUILD=1)
endif()

# Per-test time limit [s]. Under AddressSanitizer + UndefinedBehaviorSanitizer
# (`make sanitize`) the CPU-bound tests run about 20x slower (measured:
# ClosedChain.MomentumConservedAndLoopsClosedOverAMinuteWithJointTorques,
# 1.6 CPU-s in Release, 35.6 under the sanitizers), so the slowest ones
# (the srtune tests, 100 s in Release) would pass 900 s; there the limit
# stays a guard against a hang, not a speed test.
if(SRW_SANITIZE)
  set(SRW_TEST_TIMEOUT 3600)
else()
  set(SRW_TEST_TIMEOUT 900)
endif()

# srw_add_test_folder(<folder under tests/> <libraries...>)
function(srw_add_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${folder}/test_*.cpp)
  string(REPLACE "/" "_" prefix ${folder})
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    set(libraries ${ARGN})
    if(name MATCHES "^test_mujoco_")
      if(NOT SRW_HAVE_MUJOCO)
        add_test(NAME ${folder}.${name}.skipped_without_mujoco
                 COMMAND sh -c "echo 'SKIPPED: ${name} needs MuJoCo (libmujoco-dev), which was not found'; exit 77")
        set_tests_properties(${folder}.${name}.skipped_without_mujoco PROPERTIES SKIP_RETURN_CODE 77)
        continue()
      endif()
      list(APPEND libraries srw_mujoco)
    endif()
    set(target ${prefix}_${name})
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE srw_test_support srw_warnings ${libraries})
    # Command-line tests run the apps: build every app before any test.
    foreach(app IN ITEMS srmodel srclear srexec srtune srplan srview srcampaign)
      if(TARGET ${app})
        add_dependencies(${target} ${app})
      endif()
    endforeach()
    gtest_discover_tests(${target} TEST_PREFIX "${folder}." DISCOVERY_MODE PRE_TEST
                         DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${SRW_TEST_TIMEOUT})
  endforeach()
endfunction()

# urdfdom: the export tests parse the URDF with the parser ROS tools use.
srw_add_test_folder(core srw_core urdfdom::urdfdom_model)
# The apps' shared contract (signals, output paths, bad input): runs them.
srw_add_test_folder(apps srw_core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/collision/CMakeLists.txt)
  add_subdirectory(collision)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/control/CMakeLists.txt)
  add_subdirectory(control)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/planning/CMakeLists.txt)
  add_subdirectory(planning)
endif()
if(TARGET srw_view)
  add_subdirectory(view)
endif()
if(TARGET srw_tuning)
  srw_add_test_folder(control/tuning srw_tuning)
endif()
if(TARGET srw_campaign)
  add_subdirectory(campaign)
endif()
