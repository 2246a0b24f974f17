#!/usr/bin/env bash
# Bad configs and folders for cases_cli.cmake.  make_inputs_cli.sh IN_DIR SHARED_DATA_DIR
set -euo pipefail
in=$1
d=$in/cli
mkdir -p "$d"

# MapperConfig YAML files: absurd sizes, wrong types, non-finite, unknown, dotted and
# moved (former flat) keys, sections that are not mappings, empty and not YAML at all.
printf 'map:\n  gaussian_k: 100000000\n' > "$d/gaussian_k_huge.yaml"
printf 'map:\n  epsilon: five centimetres\n' > "$d/epsilon_text.yaml"
printf 'prior: {output_drift: rtk}\n' > "$d/output_drift_unknown.yaml"
printf 'prior: {accel_sigma: 1.0, accel_sigma_min: 1.5}\n' > "$d/accel_min_above_bound.yaml"
printf 'map:\n  epsilon: .nan\n' > "$d/epsilon_nan.yaml"
printf 'map:\n  r_max: .inf\n' > "$d/r_max_inf.yaml"
printf 'scan:\n  voxel_leaf: -0.5\n' > "$d/voxel_negative.yaml"
printf 'fallback:\n  min_correspondences: -1\n' > "$d/count_negative.yaml"
printf 'icp:\n  max_iterations: 2.5\n' > "$d/iterations_real.yaml"
printf 'map:\n  epsilon: 0.05\nvoxle_leaf: 0.5\n' > "$d/unknown_key.yaml"
printf 'scan:\n  voxle_leaf: 0.5\n' > "$d/unknown_section_key.yaml"
printf 'penalties.attitude.gravity_arm: 2.0\n' > "$d/flat_key.yaml"
printf 'epsilon: 0.05\n' > "$d/moved_key.yaml"
printf 'icp_max_iterations: 30\n' > "$d/moved_icp_key.yaml"
printf 'map_index: incremental\n' > "$d/moved_map_index.yaml"
printf 'penalties: 2.0\n' > "$d/section_scalar.yaml"
printf 'penalties:\n  attitude: 2.0\n' > "$d/subsection_scalar.yaml"
printf 'map:\n  epsilon: [0.05, 0.1]\n' > "$d/list_value.yaml"
printf 'map:\n  epsilon: 0.05\n  epsilon: 0.5\n' > "$d/twice.yaml"
printf 'icp:\n  robust_kernel:\n    type: tukey\n' > "$d/kernel_unknown.yaml"
printf 'mode: fast\n' > "$d/mode_unknown.yaml"
printf 'scan:\n  min_range: 200\n' > "$d/min_above_max.yaml"
: > "$d/empty.yaml"
printf '# only a comment\n' > "$d/comment_only.yaml"
printf 'map: {epsilon: [0.05\n' > "$d/broken.yaml"
head -c 512 /dev/zero | tr '\0' '\377' > "$d/binary.yaml"

# Folders and files for --out.
mkdir -p "$d/dataset" "$d/not_an_output"
printf 'a dataset file\n' > "$d/dataset/manifest.yaml"
printf 'notes\n' > "$d/not_an_output/notes.txt"
printf 'a file\n' > "$d/a_file"

# penalty_icp_pair: a small target (three planes), a shifted source, an all-NaN
# source, and guesses that are not rigid transforms.
python3 - "$d" <<'PY'
import sys
d = sys.argv[1]
pts = []
for i in range(20):
    for j in range(20):
        a, b = 0.1 * i, 0.1 * j
        pts += [(a, b, 0.0), (a, 0.0, b), (0.0, a, b)]
def pcd(path, rows):
    with open(path, "w") as f:
        f.write("VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n")
        f.write("WIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n"
                % (len(rows), len(rows)))
        for r in rows:
            f.write(" ".join(str(v) for v in r) + "\n")
pcd(d + "/target.pcd", pts)
pcd(d + "/source.pcd", [(x + 0.05, y - 0.03, z + 0.02) for x, y, z in pts])
pcd(d + "/all_nan.pcd", [("nan", "nan", "nan")] * 200)
PY
printf '2 0 0 0\n0 2 0 0\n0 0 2 0\n0 0 0 1\n' > "$d/guess_scaled.txt"
printf '1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0\n' > "$d/guess_short.txt"
printf '1 0 0 nan\n0 1 0 0\n0 0 1 0\n0 0 0 1\n' > "$d/guess_nan.txt"
printf '1 0 0 40\n0 1 0 0\n0 0 1 0\n0 0 0 1\n' > "$d/guess_far.txt"
printf '1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n7\n' > "$d/guess_long.txt"
