#pragma once
/// @file
/// The page template and script, compiled in from view/page.html and
/// view/page.js (view/CMakeLists.txt), and the three.js folder CMake found.
namespace srw {
extern const char* const kThreeJsConfiguredDirectory;
extern const char* const kPageHtml;
extern const char* const kPageJs;
}  // namespace srw
