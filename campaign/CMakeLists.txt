# srw_campaign: Monte-Carlo campaigns of capture plans and executions
# (issue 13): campaign files, one sample (perturb, plan, execute, verify),
# the threaded runner with its append-only records, the aggregation and,
# when MPI is found, the distribution of samples over ranks. Depends on
# srw_planning and srw_control; nothing depends on it but apps/srcampaign.
add_library(srw_campaign
  campaign_file.cpp
  campaign_sample.cpp
  campaign_run.cpp
  campaign_summary.cpp
  campaign_processes.cpp
)
target_include_directories(srw_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(srw_campaign PUBLIC srw_planning srw_control srw_core nlohmann_json::nlohmann_json
                      PRIVATE srw_warnings)
target_compile_features(srw_campaign PUBLIC cxx_std_17)
find_package(Threads REQUIRED)
target_link_libraries(srw_campaign PUBLIC Threads::Threads)

# MPI is optional: without it srcampaign runs threads only (and says so
# when started under mpirun).
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_sources(srw_campaign PRIVATE campaign_mpi.cpp)
  target_link_libraries(srw_campaign PUBLIC MPI::MPI_CXX)
  target_compile_definitions(srw_campaign PUBLIC SRW_HAVE_MPI=1)
  message(STATUS "MPI found (${MPIEXEC_EXECUTABLE}): srcampaign distributes samples over ranks")
else()
  message(STATUS "MPI not found: srcampaign runs on threads only (install libopenmpi-dev for ranks)")
endif()
set(SRW_HAVE_MPI ${MPI_CXX_FOUND} PARENT_SCOPE)
