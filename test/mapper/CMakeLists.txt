if(TARGET pcl_penalty_icp_mapper AND TARGET pcl_penalty_icp_sim)
  if(PCL_PENALTY_ICP_LONG_TESTS)
    # One ctest: the MiniMapping fixture maps mini four times; once is enough.
    ppi_add_test(test_mapper test_mapper.cpp WHOLE LIBS pcl_penalty_icp::mapper pcl_penalty_icp::sim pcl_kdtree)
    # The checks that need the paper's scale: skidoo and lake, two configurations each.
    # Deskew on distorted mini removes at least half of
    # the blur the distortion adds to the baseline, and baseline RPE improves.
    ppi_add_test(test_deskew_mapping test_deskew_mapping.cpp WHOLE LIBS pcl_penalty_icp::mapper pcl_penalty_icp::sim pcl_penalty_icp::eval)
    ppi_add_test(test_mapper_large test_mapper_large.cpp WHOLE LIBS pcl_penalty_icp::mapper pcl_penalty_icp::sim pcl_kdtree)
  endif()
  # The mapper's modules on synthetic input and real data, one file per module.
  ppi_add_test(test_mapper_units test_mapper_config.cpp LIBS pcl_penalty_icp::mapper pcl_kdtree pcl_octree)
  target_sources(test_mapper_units PRIVATE
    test_local_map.cpp
    test_cut_map_tree.cpp
    test_target_grid.cpp
    test_map_storage.cpp
    test_incremental_cut_map.cpp
    test_mapper_threads.cpp
    test_scan_filter.cpp
    test_prior.cpp
    test_pose_filter.cpp
    test_accel_noise_estimator.cpp
    test_drift_smoother.cpp
    test_map_alignment.cpp
    test_map_anchor.cpp
    test_mapper_fallbacks.cpp
    test_mapper_drift_outputs.cpp
    test_real_data.cpp)
  # Motion compensation: a simulated sweep, the IMU rate, a real KITTI-360 sweep.
  ppi_add_test(test_deskew test_deskew.cpp LIBS pcl_penalty_icp::mapper pcl_penalty_icp::sim)
  ppi_add_test(test_run_safety test_run_safety.cpp LIBS pcl_penalty_icp::mapper)
endif()
