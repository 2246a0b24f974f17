# Hostile flags, configs and output folders.
set(PM $<TARGET_FILE:penalty_mapper>)
set(PAIR $<TARGET_FILE:penalty_icp_pair>)
set(SIM $<TARGET_FILE:simulate_forest>)
set(CLI @IN@/cli)
# CLI11's exit status for a value its validator refuses.
set(FLAG_RC 105)

# --- numeric flags: negative, NaN, infinite, huge, not a number ---------------------
ppi_hostile_case(cli_mapper_every_negative RC ${FLAG_RC} MESSAGE "--every: '-1'"
  COMMAND ${PM} --every -1 --out @OUT@/o)
ppi_hostile_case(cli_mapper_every_zero RC ${FLAG_RC} MESSAGE "--every: '0'"
  COMMAND ${PM} --every 0 --out @OUT@/o)
ppi_hostile_case(cli_mapper_first_negative RC ${FLAG_RC} MESSAGE "--first: '-1'"
  COMMAND ${PM} --first -1 --out @OUT@/o)
ppi_hostile_case(cli_mapper_max_scans_huge RC ${FLAG_RC}
  MESSAGE "--max-scans: '99999999999999999999'"
  COMMAND ${PM} --max-scans 99999999999999999999 --out @OUT@/o)
ppi_hostile_case(cli_mapper_seed_negative RC ${FLAG_RC} MESSAGE "--seed: '-1'"
  COMMAND ${PM} --seed -1 --out @OUT@/o)
ppi_hostile_case(cli_mapper_epsilon_negative RC ${FLAG_RC} MESSAGE "--epsilon: '-0.05'"
  COMMAND ${PM} --epsilon -0.05 --out @OUT@/o)
ppi_hostile_case(cli_mapper_epsilon_nan RC ${FLAG_RC} MESSAGE "--epsilon: 'nan'"
  COMMAND ${PM} --epsilon nan --out @OUT@/o)
ppi_hostile_case(cli_mapper_epsilon_tiny RC 1 MESSAGE "epsilon must be in .*--epsilon"
  COMMAND ${PM} --epsilon 1e-9 --out @OUT@/o)
ppi_hostile_case(cli_mapper_voxel_inf RC ${FLAG_RC} MESSAGE "--voxel: 'inf'"
  COMMAND ${PM} --voxel inf --out @OUT@/o)
ppi_hostile_case(cli_mapper_voxel_text RC ${FLAG_RC} MESSAGE "--voxel: 'fine'"
  COMMAND ${PM} --voxel fine --out @OUT@/o)
ppi_hostile_case(cli_mapper_r_max_nan RC ${FLAG_RC} MESSAGE "--r-max: 'nan'"
  COMMAND ${PM} --r-max nan --out @OUT@/o)
ppi_hostile_case(cli_mapper_mode_unknown RC 1 MESSAGE "unknown mapper mode 'fast'"
  COMMAND ${PM} --mode fast --out @OUT@/o)
ppi_hostile_case(cli_mapper_preset_unknown RC 1 MESSAGE "unknown preset 'moon'"
  COMMAND ${PM} --preset moon --out @OUT@/o)
ppi_hostile_case(cli_pair_max_distance_nan RC ${FLAG_RC} MESSAGE "--max-distance: 'nan'"
  COMMAND ${PAIR} ${CLI}/source.pcd ${CLI}/target.pcd -o @OUT@/a.pcd --max-distance nan)
ppi_hostile_case(cli_pair_iterations_negative RC ${FLAG_RC} MESSAGE "--iterations: '-5'"
  COMMAND ${PAIR} ${CLI}/source.pcd ${CLI}/target.pcd -o @OUT@/a.pcd --iterations -5)
ppi_hostile_case(cli_pair_voxel_negative RC ${FLAG_RC} MESSAGE "--voxel: '-0.1'"
  COMMAND ${PAIR} ${CLI}/source.pcd ${CLI}/target.pcd -o @OUT@/a.pcd --voxel -0.1)
ppi_hostile_case(cli_pair_kernel_scale_inf RC ${FLAG_RC} MESSAGE "--kernel-scale: 'inf'"
  COMMAND ${PAIR} ${CLI}/source.pcd ${CLI}/target.pcd -o @OUT@/a.pcd --kernel-scale inf)
ppi_hostile_case(cli_pair_scale_negative RC ${FLAG_RC} MESSAGE "--scale: '-1'"
  COMMAND ${PAIR} ${CLI}/source.pcd ${CLI}/target.pcd -o @OUT@/a.pcd --scale -1)
ppi_hostile_case(cli_sim_every_negative RC ${FLAG_RC} MESSAGE "--every: '-2'"
  COMMAND ${SIM} --every -2 --out @OUT@/ds)
ppi_hostile_case(cli_sim_max_scans_negative RC ${FLAG_RC} MESSAGE "--max-scans: '-1'"
  COMMAND ${SIM} --max-scans -1 --out @OUT@/ds)
ppi_hostile_case(cli_sim_snow_nan RC ${FLAG_RC} MESSAGE "--snow: 'nan'"
  COMMAND ${SIM} --snow nan --out @OUT@/ds)
ppi_hostile_case(cli_sim_snow_above_one RC ${FLAG_RC} MESSAGE "--snow: '2'"
  COMMAND ${SIM} --snow 2 --out @OUT@/ds)
ppi_hostile_case(cli_sim_yaw_offset_inf RC ${FLAG_RC} MESSAGE "--yaw-offset: 'inf'"
  COMMAND ${SIM} --yaw-offset inf --out @OUT@/ds)

# --- penalty_icp_pair: implausible inputs -------------------------------------------
ppi_hostile_case(cli_pair_all_nan_source RC 1 MESSAGE "all_nan.pcd has no finite points"
  COMMAND ${PAIR} ${CLI}/all_nan.pcd ${CLI}/target.pcd -o @OUT@/a.pcd)
ppi_hostile_case(cli_pair_guess_scaled RC 1
  MESSAGE "guess_scaled.txt: the guess's 3x3 block is not a rotation"
  COMMAND ${PAIR} ${CLI}/source.pcd ${CLI}/target.pcd -o @OUT@/a.pcd
    --guess ${CLI}/guess_scaled.txt)
ppi_hostile_case(cli_pair_guess_short RC 1 MESSAGE "guess_short.txt: expected 16 numbers"
  COMMAND ${PAIR} ${CLI}/source.pcd ${CLI}/target.pcd -o @OUT@/a.pcd
    --guess ${CLI}/guess_short.txt)
ppi_hostile_case(cli_pair_guess_long RC 1 MESSAGE "guess_long.txt: more than 16 numbers"
  COMMAND ${PAIR} ${CLI}/source.pcd ${CLI}/target.pcd -o @OUT@/a.pcd
    --guess ${CLI}/guess_long.txt)
ppi_hostile_case(cli_pair_guess_far RC 2 MESSAGE "converged: no"
  COMMAND ${PAIR} ${CLI}/source.pcd ${CLI}/target.pcd -o @OUT@/a.pcd
    --guess ${CLI}/guess_far.txt)

# --- MapperConfig YAML ----------------------------------------------------------------
foreach(c
    "gaussian_k_huge|gaussian_k_huge.yaml: MapperConfig: map.gaussian_k must be in \\[3, 1000\\]"
    "epsilon_text|epsilon_text.yaml: bad value for 'map.epsilon'"
    "epsilon_nan|epsilon_nan.yaml: MapperConfig: map.epsilon must be"
    "r_max_inf|r_max_inf.yaml: MapperConfig: map.r_max must be finite"
    "voxel_negative|voxel_negative.yaml: MapperConfig: scan.voxel_leaf must be"
    "count_negative|count_negative.yaml: bad value for 'fallback.min_correspondences'"
    "iterations_real|iterations_real.yaml: bad value for 'icp.max_iterations'"
    "unknown_key|unknown_key.yaml: unknown mapper config key 'voxle_leaf'"
    "unknown_section_key|unknown_section_key.yaml: unknown mapper config key 'scan.voxle_leaf'"
    "flat_key|flat_key.yaml: unknown mapper config key 'penalties.attitude.gravity_arm'"
    "moved_key|moved_key.yaml: key 'epsilon' moved to 'map.epsilon'"
    "moved_icp_key|moved_icp_key.yaml: key 'icp_max_iterations' moved to 'icp.max_iterations'"
    "moved_map_index|moved_map_index.yaml: key 'map_index' moved to 'map_index.type'"
    "section_scalar|section_scalar.yaml: mapper config key 'penalties' must be a mapping"
    "subsection_scalar|subsection_scalar.yaml: mapper config key 'penalties.attitude' must be a mapping"
    "list_value|list_value.yaml: bad value for 'map.epsilon'"
    "twice|twice.yaml: mapper config key 'map.epsilon' is given twice"
    "kernel_unknown|kernel_unknown.yaml: bad value for 'icp.robust_kernel.type'"
    "output_drift_unknown|output_drift_unknown.yaml: bad value for 'prior.output_drift': unknown output drift 'rtk'"
    "accel_min_above_bound|accel_min_above_bound.yaml: MapperConfig: prior.accel_sigma_min must be in .0.001, 1. .got 1.5."
    "mode_unknown|mode_unknown.yaml: bad value for 'mode'"
    "min_above_max|min_above_max.yaml: MapperConfig: scan.min_range must be"
    "empty|empty.yaml: mapper config is empty"
    "comment_only|comment_only.yaml: mapper config is empty"
    "broken|broken.yaml: cannot read mapper config"
    "binary|binary.yaml: mapper config must be a YAML mapping")
  string(FIND "${c}" "|" bar)
  string(SUBSTRING "${c}" 0 ${bar} name)
  math(EXPR bar "${bar} + 1")
  string(SUBSTRING "${c}" ${bar} -1 regex)
  ppi_hostile_case(cli_config_${name} RC 1 MESSAGE "${regex}"
    COMMAND ${PM} --config ${CLI}/${name}.yaml --out @OUT@/o)
endforeach()
ppi_hostile_case(cli_config_missing RC 1 MESSAGE "no_such.yaml: cannot read mapper config"
  COMMAND ${PM} --config ${CLI}/no_such.yaml --out @OUT@/o)

# --- output folders -------------------------------------------------------------------
ppi_hostile_case(cli_out_is_dataset RC 1 MESSAGE "--out .*/dataset is the dataset .*/dataset"
  COMMAND ${PM} --dataset ${CLI}/dataset --out ${CLI}/dataset)
ppi_hostile_case(cli_out_inside_dataset RC 1
  MESSAGE "--out .*/dataset/run is the dataset .*/dataset or inside it"
  COMMAND ${PM} --dataset ${CLI}/dataset --out ${CLI}/dataset/run)
ppi_hostile_case(cli_out_is_a_file RC 1 MESSAGE "--out .*a_file exists and is not a folder"
  COMMAND ${PM} --dataset ${CLI}/dataset --out ${CLI}/a_file)
ppi_hostile_case(cli_out_holds_other_files RC 1
  MESSAGE "--out .*not_an_output holds 'notes.txt'"
  COMMAND ${PM} --dataset ${CLI}/dataset --out ${CLI}/not_an_output)

# --- runs on a tiny simulated dataset (cli_scenarios.sh) ------------------------------
set(SCEN bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_scenarios.sh)
ppi_hostile_case(cli_run_sigterm RC 143 MESSAGE "summary.txt: complete +no \\(interrupted at scan index"
  COMMAND ${SCEN} sigterm ${SIM} ${PM} @OUT@)
ppi_hostile_case(cli_run_sigint RC 130 MESSAGE "summary.txt: complete +no \\(interrupted at scan index"
  COMMAND ${SCEN} sigint ${SIM} ${PM} @OUT@)
ppi_hostile_case(cli_run_old_output RC 0 MESSAGE "out replaced as a whole"
  COMMAND ${SCEN} old_output ${SIM} ${PM} @OUT@)
ppi_hostile_case(cli_run_stale_temporaries RC 0
  MESSAGE "removed .*out.tmp-2147483646, the unfinished output of a killed run"
  COMMAND ${SCEN} stale ${SIM} ${PM} @OUT@)
ppi_hostile_case(cli_run_out_holds_dataset RC 1 MESSAGE "--out .* holds the dataset .*/ds"
  COMMAND ${SCEN} dataset_in_out ${SIM} ${PM} @OUT@)
