# pcl_penalty_icp::app: the programs' side (the OpenMP wait policy and the malloc
# policy; Ctrl-C handling is tested through penalty_mapper in the hostile suite).
if(TARGET pcl_penalty_icp_app AND OpenMP_CXX_FOUND)
  add_executable(omp_wait_policy_probe omp_wait_policy_probe.cpp)
  target_link_libraries(omp_wait_policy_probe PRIVATE pcl_penalty_icp::app OpenMP::OpenMP_CXX)
  target_compile_options(omp_wait_policy_probe PRIVATE ${PPI_WARNINGS})
  ppi_add_test(test_omp_wait_policy test_omp_wait_policy.cpp)
  target_compile_definitions(test_omp_wait_policy PRIVATE
    OMP_WAIT_POLICY_PROBE="$<TARGET_FILE:omp_wait_policy_probe>")
  add_dependencies(test_omp_wait_policy omp_wait_policy_probe)
  ppi_add_test(test_malloc_policy test_malloc_policy.cpp LIBS pcl_penalty_icp::app)
endif()
