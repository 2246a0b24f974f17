# pcl_penalty_icp dataset manifest
format: pcl_penalty_icp_dataset
version: 1
name: forest
preset: small
seed: 7
counts:
  scans: 0
  gnss: 0
  imu: 0
  ground_truth: 0
extrinsics:
  T_scan_imu: [1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0.2, 0, 0, 0, 1]
  gnss_lever_arm_scan: [0, 0.5, 1]
enu_origin: [48.1, 11.5, 520]
sensor:
  lidar: RS-16
