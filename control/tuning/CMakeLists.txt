# srw_tuning: automatic tuning of the tracking law's gains on the executor
# (NLopt), and the lower bound on the settling time that the torque limits
# impose (per-axis bang-bang bound; time-optimal manoeuvre with Ipopt).
# NLopt's C++ API only (never link the C-only nlopt too). Debian installs two
# configs both named NLoptConfig.cmake, in cmake/nlopt (target NLopt::nlopt)
# and cmake/nlopt_cxx (NLopt::nlopt_cxx); `find_package(NLopt NAMES nlopt_cxx)`
# looks for nlopt_cxxConfig.cmake and finds neither, so point at the second.
if(NOT NLopt_DIR)
  find_path(SRW_NLOPT_CXX_CONFIG_DIR NLoptConfig.cmake
    PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx lib/cmake/nlopt_cxx lib64/cmake/nlopt_cxx)
  if(SRW_NLOPT_CXX_CONFIG_DIR)
    set(NLopt_DIR ${SRW_NLOPT_CXX_CONFIG_DIR})
  endif()
endif()
find_package(NLopt CONFIG REQUIRED)
if(NOT TARGET NLopt::nlopt_cxx)
  message(FATAL_ERROR "NLopt's C++ library (NLopt::nlopt_cxx, Debian libnlopt-cxx-dev) not found; found ${NLopt_DIR}")
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(SRW_TUNING_IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Threads REQUIRED)

add_library(srw_tuning
  tuning_settings.cpp
  gain_parameters.cpp
  tuning_objective.cpp
  settling_bound.cpp
  time_optimal.cpp
  gain_tuner.cpp
  tuning_report.cpp
)
target_include_directories(srw_tuning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(srw_tuning
  PUBLIC srw_control
  PRIVATE NLopt::nlopt_cxx PkgConfig::SRW_TUNING_IPOPT Threads::Threads nlohmann_json::nlohmann_json srw_warnings)
target_compile_features(srw_tuning PUBLIC cxx_std_17)
# Ipopt's headers bring ~90 unused-parameter warnings unless they are system
# headers; pkg-config's -DHAVE_CSTDDEF comes with the imported target.
get_target_property(_srw_tuning_ipopt_includes PkgConfig::SRW_TUNING_IPOPT INTERFACE_INCLUDE_DIRECTORIES)
set_target_properties(PkgConfig::SRW_TUNING_IPOPT PROPERTIES
  INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_srw_tuning_ipopt_includes}")
