# The planner's tests (tests/planning/test_*.cpp), linked to srw_planning.
srw_add_test_folder(planning srw_planning)
# The command-line test reads srplan's JSON report.
target_link_libraries(planning_test_srplan_cli PRIVATE nlohmann_json::nlohmann_json)
