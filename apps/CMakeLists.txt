# Thin command-line tools: parse arguments, call the libraries, write files.
add_library(srw_app_support STATIC support/app_main.cpp support/gnuplot.cpp)
find_package(Threads REQUIRED)
# Threads: the signal-cleanup thread (support/app_main.hpp).
target_link_libraries(srw_app_support PUBLIC srw_core Threads::Threads PRIVATE srw_warnings)

function(srw_add_app name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE srw_app_support CLI11::CLI11 nlohmann_json::nlohmann_json srw_warnings ${ARGN})
endfunction()

srw_add_app(srmodel srw_core)
# Apps of the later libraries are built when their library exists.
if(TARGET srw_collision AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/srclear.cpp)
  srw_add_app(srclear srw_collision)
endif()
if(TARGET srw_control AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/srexec.cpp)
  srw_add_app(srexec srw_control srw_view srw_planning)  # view, planning: --view and capture scenarios
  # Capture scenarios read capture target files and place the arms by IK.
  target_sources(srexec PRIVATE srexec_capture.cpp)
endif()
if(TARGET srw_control AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/srtune.cpp)
  srw_add_app(srtune srw_tuning)
endif()
if(TARGET srw_planning AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/srplan.cpp)
  srw_add_app(srplan srw_planning srw_view)
endif()
if(TARGET srw_view AND TARGET srw_planning AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/srview.cpp)
  srw_add_app(srview srw_view srw_planning)  # planning: a capture target's handles
endif()
if(TARGET srw_campaign AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/srcampaign.cpp)
  srw_add_app(srcampaign srw_campaign)
endif()
