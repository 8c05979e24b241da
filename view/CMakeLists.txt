# srw_view: the self-contained HTML 3D view (srview, and srplan/srexec
# --view). Depends on srw_core and srw_collision only.
#
# three.js is Debian's libjs-three, read when a page is written (it is
# inlined into every page); its folder found here is the default, and
# $SRW_THREE_JS_DIR overrides it at run time (view/scene_view.hpp).
find_path(SRW_THREE_JS_DIR three.min.js
  PATHS /usr/share/javascript/three /usr/share/nodejs/three/build
  NO_DEFAULT_PATH
  DOC "folder of three.js (Debian's libjs-three: /usr/share/javascript/three)")
if(SRW_THREE_JS_DIR)
  file(STRINGS ${SRW_THREE_JS_DIR}/three.min.js SRW_THREE_REVISION_LINE REGEX "REVISION=\"[0-9]+\"" LIMIT_COUNT 1 LENGTH_MAXIMUM 100000000)
  string(REGEX MATCH "REVISION=\"([0-9]+)\"" _ "${SRW_THREE_REVISION_LINE}")
  message(STATUS "three.js r${CMAKE_MATCH_1} in ${SRW_THREE_JS_DIR} (for srview pages)")
else()
  set(SRW_THREE_JS_DIR "")
  message(WARNING "three.js not found (Debian package libjs-three): srview pages cannot be written until it is installed")
endif()

# The page template and script are compiled in: an edit re-runs configure.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS page.html page.js)
file(READ page.html SRW_PAGE_HTML)
file(READ page.js SRW_PAGE_JS)
configure_file(page_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp @ONLY)

add_library(srw_view scene_view.cpp ${CMAKE_CURRENT_BINARY_DIR}/page_assets.cpp)
target_include_directories(srw_view PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(srw_view PUBLIC srw_core srw_collision PRIVATE nlohmann_json::nlohmann_json srw_warnings)
set_target_properties(srw_view PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
