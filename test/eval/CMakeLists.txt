ppi_add_test(test_trajectory_metrics test_trajectory_metrics.cpp LIBS pcl_penalty_icp::eval)
ppi_add_test(test_map_metrics test_map_metrics.cpp LIBS pcl_penalty_icp::eval)
