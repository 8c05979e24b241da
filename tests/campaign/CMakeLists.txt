# The campaign's tests (tests/campaign/test_*.cpp), linked to srw_campaign.
srw_add_test_folder(campaign srw_campaign)
# The command-line test runs mpirun when the build has MPI.
if(SRW_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(campaign_test_srcampaign_cli PRIVATE SRW_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
