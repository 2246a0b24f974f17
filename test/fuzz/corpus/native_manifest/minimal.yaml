format: pcl_penalty_icp_dataset
version: 1
