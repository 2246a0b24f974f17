mode: penalty
scan:
  min_range: 1.0
  max_range: 80
  voxel_leaf: 0.2
map:
  epsilon: 0.1
  r_max: 50
  gaussian_k: 12
map_index: {type: incremental, rebuild_distance: 3}
icp:
  max_iterations: 30
  cost_mode: point-to-plane
  robust_kernel: {type: huber, scale: 3}
prior: {gnss_max_sigma: 0.5}
gate: {sigmas: 5, max_rejections: 3}
penalties:
  attitude:
    gravity_arm: 10
    heading_stddev: 0.05
  gnss_covariance_scale: 1
fallback: {max_translation: 3}
parallelism: {threads: 1}
