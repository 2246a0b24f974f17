# Hostile files: scans, streams, manifests, bags, penalty files. Inputs come from
# make_inputs_files.sh; every case ends with exit status 1 and a message naming the
# bad file (the scan, the stream and line, the manifest and key), except where a
# file that looks odd is valid and read correctly.
set(mapper $<TARGET_FILE:penalty_mapper>)
set(pair $<TARGET_FILE:penalty_icp_pair>)

# mapper_dataset_cases(<message prefix regex> <name|why>...): one case per dataset
# folder @IN@/<name>, each refused with a message "<name>/<prefix><why>".
function(mapper_dataset_cases prefix)
  foreach(spec ${ARGN})
    string(REPLACE "|" ";" parts "${spec}")
    list(GET parts 0 name)
    list(GET parts 1 why)
    ppi_hostile_case(files.${name} RC 1 TIMEOUT 60
      MESSAGE "${name}/${prefix}${why}"
      COMMAND ${mapper} --dataset @IN@/${name} --out @OUT@/run --quiet)
  endforeach()
endfunction()

# Scan folders whose first scan is bad: one checked reader refuses each.
mapper_dataset_cases("000000\\.pcd: .*"
    "pcd_empty|empty file \\(0 bytes\\)"
    "pcd_text|not a PCD file"
    "pcd_random|not a PCD file"
    "pcd_points_small|POINTS does not describe the data"
    "pcd_truncated|truncated: 1000 bytes of binary data"
    "pcd_trailing|POINTS does not describe the data"
    "pcd_wh_mismatch|POINTS 100 is not WIDTH 10 x HEIGHT 1"
    "pcd_bomb|more than LZF can expand"
    "pcd_compressed_lie|says 100000 compressed bytes"
    "pcd_ascii_short|truncated: 2 data lines, POINTS says 5"
    "pcd_ascii_garbage|value 'five' is not a number"
    "pcd_no_xyz|PCD has no field 'x'"
    "pcd_x_int|field 'x' is not one float32 or float64"
    "pcd_bad_type|field 'z' has TYPE 'F' SIZE 3"
    "pcd_huge|point 1 has x = 1\\.?[0-9]*e\\+30, beyond the plausible 10000 m"
    "pcd_inf|point 1 has x = inf"
    "pcd_no_data_line|the header has no DATA line")

# KITTI .bin folders: random bytes and absurd values are refused, not registered.
mapper_dataset_cases("000000\\.bin: .*"
    "bin_random|beyond the plausible 10000 m"
    "bin_truncated|not a multiple of 16"
    "bin_huge|point 1 has x = 1\\.?[0-9]*e\\+30"
    "bin_nan|point 1 has x = nan, not finite")

# Native datasets: the manifest's extrinsics must be rigid, the streams well formed.
mapper_dataset_cases(""
    "native_scaled_rotation|manifest\\.yaml: extrinsics\\.T_scan_imu: the rotation part is not a rotation"
    "native_reflection|manifest\\.yaml: extrinsics\\.T_scan_imu: .*det R = -1"
    "native_bad_last_row|manifest\\.yaml: extrinsics\\.T_scan_imu: the last row"
    "native_far_lever_arm|manifest\\.yaml: extrinsics\\.gnss_lever_arm_scan: a lever arm of 5000 m"
    "native_gnss_nan|gnss\\.csv:3: e 'nan' is not a finite number"
    "native_gnss_missing_column|gnss\\.csv:2: expected 11 fields, found 10"
    "native_imu_out_of_order|imu\\.csv: stamps out of order at record 2"
    "native_imu_not_unit|imu\\.csv:3: quaternion is not unit"
    "native_scan_bad|scans/000001\\.pcd: broken PCD file: truncated")

# KITTI raw drives: a bad OXTS record or a calibration that is not rigid.
mapper_dataset_cases(""
    "kitti_oxts_short|oxts/data/0000000001\\.txt:1: expected 30 fields, found 29"
    "kitti_oxts_nan|oxts/data/0000000001\\.txt:1: field 1 'nan' is not a finite"
    "kitti_calib_not_rotation|calib_imu_to_velo\\.txt:1: R is not a rotation")

# penalty_icp_pair: bad clouds as source or target, bad penalty files.
foreach(spec
    "empty|empty file \\(0 bytes\\)"
    "text|not a PCD file"
    "bomb|.*more than LZF can expand"
    "truncated|truncated: 1000 bytes")
  string(REPLACE "|" ";" parts "${spec}")
  list(GET parts 0 name)
  list(GET parts 1 why)
  ppi_hostile_case(files.pair_source_${name} RC 1 TIMEOUT 60
    MESSAGE "pair/${name}\\.pcd: broken PCD file: ${why}"
    COMMAND ${pair} @IN@/pair/${name}.pcd @IN@/pair/good.pcd -o @OUT@/a.pcd)
  ppi_hostile_case(files.pair_target_${name} RC 1 TIMEOUT 60
    MESSAGE "pair/${name}\\.pcd: broken PCD file: ${why}"
    COMMAND ${pair} @IN@/pair/good.pcd @IN@/pair/${name}.pcd -o @OUT@/a.pcd)
endforeach()
# float64 x y z are converted, not read as zeros: the same points align exactly.
ppi_hostile_case(files.pair_float64_cloud RC 0 TIMEOUT 60
  MESSAGE "target 400 points.*converged: yes.*pair/f64\\.pcd"
  COMMAND ${pair} @IN@/pair/good.pcd @IN@/pair/f64.pcd -o @OUT@/a.pcd)
foreach(spec
    "pen_eleven|:2: expected 12 numbers .*found 11 fields"
    "pen_trailing|:2: expected 12 numbers .*found 13 fields"
    "pen_nan|:2: qz 'nan' is not a finite number"
    "pen_negative|:2: the covariance is not positive definite"
    "pen_not_pd|:1: the covariance is not positive definite"
    "pen_binary|:1: ")
  string(REPLACE "|" ";" parts "${spec}")
  list(GET parts 0 name)
  list(GET parts 1 why)
  ppi_hostile_case(files.pair_${name} RC 1 TIMEOUT 60
    MESSAGE "pair/${name}\\.txt${why}"
    COMMAND ${pair} @IN@/pair/good.pcd @IN@/pair/good.pcd
      --penalties @IN@/pair/${name}.txt -o @OUT@/a.pcd)
endforeach()
