# The view's tests (tests/view/test_*.cpp), linked to srw_view. The browser
# test runs Debian's chromium and decodes its screenshots with libpng.
find_package(PNG REQUIRED)
srw_add_test_folder(view srw_view)
target_link_libraries(view_test_srview_browser PRIVATE PNG::PNG nlohmann_json::nlohmann_json)
target_compile_definitions(view_test_srview_browser PRIVATE SRW_VIEW_SCREENSHOT_DIR="${CMAKE_CURRENT_BINARY_DIR}/screenshots")
target_link_libraries(view_test_view_options PRIVATE nlohmann_json::nlohmann_json)
