# Registration points twice as dense as the default, for forests of thin trunks
# (radius 5-25 cm): `penalty_mapper --config examples/config/thin_trunks.yaml ...`.
#
# With one registration point per 0.3 m voxel (the default) a thin trunk holds one or
# two points across its visible arc, whose Gaussians (20 neighbours) span the whole
# arc: their plane faces the sensor that saw the trunk, and a scan point on the same
# trunk seen from another side lies behind it, so each such pair pulls the scan back
# towards where the map was seen from: the registrations lag along the track. At
# 0.15 m each point of the arc has a Gaussian of its own.
#
# Measured on the simulator (bench_paper, one scan in 10, motion distortion on;
# README, "Registration-point spacing"): penalty ATE on forest and lake seeds 1-3
# falls by 40-70%, the lag by 30-70%. The cost: about 1.3x the time per scan, p99
# 1.7x, and 42 instead of 28 bytes per map point (mini, bench_mapper). On the real,
# mostly planar nuScenes and KITTI-360 scans it changes nothing but the time.
map:
  target_leaf: 0.15
