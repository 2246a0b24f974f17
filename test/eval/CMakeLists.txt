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
  # A --config that cannot be read is refused by name before anything is simulated.
  add_test(NAME bench_paper_bad_config
    COMMAND bench_paper --config ${CMAKE_CURRENT_BINARY_DIR}/no_such_config.yaml
      --out ${CMAKE_CURRENT_BINARY_DIR}/bench_paper_bad_config)
  set_tests_properties(bench_paper_bad_config PROPERTIES
    PASS_REGULAR_EXPRESSION "bench_paper: --config [^\n]*no_such_config.yaml" TIMEOUT 60)
endif()

# bench_real on a subset of the shared real data (~5 s); not added without the data.
if(TARGET bench_real AND EXISTS ${PPI_SHARED_DATA_DIR}/nuscenes_keyframes
   AND EXISTS ${PPI_SHARED_DATA_DIR}/kitti360_0000_3000-3029)
  add_test(NAME bench_real_subset
    COMMAND ${CMAKE_COMMAND}
      -DBENCH=$<TARGET_FILE:bench_real>
      -DDATA=${PPI_SHARED_DATA_DIR}
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_real_subset
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_real.cmake)
  set_tests_properties(bench_real_subset PROPERTIES TIMEOUT 300)
endif()
