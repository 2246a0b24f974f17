ppi_add_test(test_native_dataset test_native_dataset.cpp LIBS pcl_penalty_icp::io)
ppi_add_test(test_trajectory_io test_trajectory_io.cpp LIBS pcl_penalty_icp::io)
ppi_add_test(test_cloud_io test_cloud_io.cpp LIBS pcl_penalty_icp::io)
ppi_add_test(test_enu test_enu.cpp LIBS pcl_penalty_icp::io)
