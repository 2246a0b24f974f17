ppi_add_test(test_native_dataset test_native_dataset.cpp LIBS pcl_penalty_icp::io)
