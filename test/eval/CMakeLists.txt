ppi_add_test(test_trajectory_metrics test_trajectory_metrics.cpp LIBS pcl_penalty_icp::eval)
ppi_add_test(test_map_metrics test_map_metrics.cpp LIBS pcl_penalty_icp::eval)

# End to end: bench_paper on the small `mini` preset (every 4th scan, first 8 mapped) in all four
# configurations; the check fails unless the CSV has one row per configuration.
if(TARGET bench_paper)
  add_test(NAME bench_paper_mini
    COMMAND ${CMAKE_COMMAND}
      -DBENCH=$<TARGET_FILE:bench_paper>
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_paper_mini
      -DMODES=prior,baseline,penalty-gnss,penalty
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_paper.cmake)
  set_tests_properties(bench_paper_mini PROPERTIES TIMEOUT 600)
endif()
