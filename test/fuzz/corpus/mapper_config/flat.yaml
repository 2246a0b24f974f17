mode: penalty
cost_mode: plane
min_range: 1.0
max_range: 80
voxel_leaf: 0.2
epsilon: 0.1
r_max: 50
gaussian_k: 12
icp_max_iterations: 30
attitude:
  gravity_arm: 10
  heading_stddev: 0.05
robust_kernel: {type: huber, scale: 3}
