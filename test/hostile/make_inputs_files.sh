#!/usr/bin/env bash
# Bad files for cases_files.cmake.  make_inputs_files.sh IN_DIR SHARED_DATA_DIR
# Scan folders (one bad scan each), native datasets with one bad stream or manifest,
# a KITTI raw drive with a bad OXTS record or calibration, and penalty_icp_pair's
# bad clouds and penalty files. Every file is small and written only under IN_DIR.
set -euo pipefail
in=$1
shared=${2:-}
/usr/bin/python3 - "$in" "$shared" <<'PY'
import math
import os
import random
import shutil
import struct
import sys

root, shared = sys.argv[1], sys.argv[2]
rng = random.Random(14)


def write(rel, data):
    path = os.path.join(root, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


def header(n, data="binary", fields="x y z", sizes="4 4 4", types="F F F",
           width=None, points=None):
    count = " ".join("1" for _ in fields.split())
    return (f"VERSION 0.7\nFIELDS {fields}\nSIZE {sizes}\nTYPE {types}\n"
            f"COUNT {count}\nWIDTH {n if width is None else width}\nHEIGHT 1\n"
            f"VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n if points is None else points}\n"
            f"DATA {data}\n").encode()


# A box of points seen from inside: a scan the mapper registers.
box = []
for i in range(400):
    u, v = rng.uniform(-8, 8), rng.uniform(-1, 3)
    side = i % 4
    box.append([(u, 8, v), (u, -8, v), (8, u, v), (-8, u, v)][side])
good_xyz = b"".join(struct.pack("<3f", *p) for p in box)
good_pcd = header(len(box)) + good_xyz

# Scan folders: one bad scan each (the mapper reads scan 0 first).
bad_pcds = {
    "pcd_empty": b"",
    "pcd_text": b"hello, this is not a point cloud\n",
    "pcd_random": bytes(rng.getrandbits(8) for _ in range(1024)),
    "pcd_points_small": header(100, points=50, width=50) + good_xyz[: 100 * 12],
    "pcd_truncated": header(len(box)) + good_xyz[: 1000],
    "pcd_trailing": header(100) + good_xyz[: 200 * 12],
    "pcd_wh_mismatch": header(100, width=10) + good_xyz[: 100 * 12],
    "pcd_bomb": header(268435456, data="binary_compressed")
                + struct.pack("<II", 1000, 268435456 * 12) + bytes(1000),
    "pcd_compressed_lie": header(10, data="binary_compressed")
                          + struct.pack("<II", 100000, 120) + bytes(50),
    "pcd_ascii_short": header(5, data="ascii") + b"1 2 3\n4 5 6\n",
    "pcd_ascii_garbage": header(2, data="ascii") + b"1 2 3\n4 five 6\n",
    "pcd_no_xyz": header(2, fields="a b c") + bytes(24),
    "pcd_x_int": header(2, types="I F F") + bytes(24),
    "pcd_bad_type": header(2, sizes="4 4 3") + bytes(22),
    "pcd_huge": header(2) + struct.pack("<6f", 1, 2, 3, 1e30, -1e30, 5),
    "pcd_inf": header(2) + struct.pack("<6f", 1, 2, 3, math.inf, 0, 5),
    "pcd_no_data_line": b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n",
}
for name, data in bad_pcds.items():
    write(f"{name}/000000.pcd", data)
    write(f"{name}/000001.pcd", good_pcd)
bad_bins = {
    "bin_random": bytes(rng.getrandbits(8) for _ in range(1024)),
    "bin_truncated": struct.pack("<5f", 1, 2, 3, 4, 5),
    "bin_huge": struct.pack("<8f", 1, 2, 3, 0, 1e30, -1e30, 2, 0),
    "bin_nan": struct.pack("<8f", 1, 2, 3, 0, math.nan, 2, 2, 0),
}
good_bin = b"".join(struct.pack("<4f", *p, 0.5) for p in box)
for name, data in bad_bins.items():
    write(f"{name}/000000.bin", data)
    write(f"{name}/000001.bin", good_bin)

# Native datasets: three scans, streams at 10 Hz; each variant breaks one thing.
ident = "[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]"
gnss = ("stamp,e,n,u,c_ee,c_en,c_eu,c_nn,c_nu,c_uu,status\n"
        + "".join(f"{0.1 * i:.1f},{0.1 * i},0,0,0.01,0,0,0.01,0,0.04,2\n"
                  for i in range(3)))
imu = ("stamp,qw,qx,qy,qz,sd_roll,sd_pitch,sd_yaw\n"
       + "".join(f"{0.1 * i:.1f},1,0,0,0,0.001,0.001,0.002\n" for i in range(3)))


def native(name, T=ident, lever="[0, 0, 0]", g=gnss, m=imu):
    write(f"{name}/manifest.yaml",
          "format: pcl_penalty_icp_dataset\nversion: 1\nname: hostile\n"
          f"extrinsics:\n  T_scan_imu: {T}\n  gnss_lever_arm_scan: {lever}\n"
          "enu_origin: [48.1, 11.5, 520]\n")
    write(f"{name}/scans.csv", "index,stamp,file\n"
          + "".join(f"{i},{0.1 * i:.1f},scans/{i:06d}.pcd\n" for i in range(3)))
    for i in range(3):
        write(f"{name}/scans/{i:06d}.pcd", good_pcd)
    write(f"{name}/gnss.csv", g)
    write(f"{name}/imu.csv", m)


native("native_scaled_rotation",
       T="[2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1]")
native("native_reflection",
       T="[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1]")
native("native_bad_last_row",
       T="[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1]")
native("native_far_lever_arm", lever="[0, 0, 5000]")
native("native_gnss_nan", g=gnss.replace("0.1,0.1,0,0", "0.1,nan,0,0"))
native("native_gnss_missing_column", g=gnss.replace(",2\n0.1,", "\n0.1,", 1))
native("native_imu_out_of_order", m=imu.replace("0.2,1,0", "0.05,1,0"))
native("native_imu_not_unit", m=imu.replace("0.1,1,0,0,0", "0.1,2,0,0,0"))
native("native_scan_bad")
write("native_scan_bad/scans/000001.pcd", bad_pcds["pcd_truncated"])

# KITTI raw drives: three OXTS records of the shared drive, no scans.
oxts = os.path.join(shared, "kitti_raw_2011_09_26_drive_0001_oxts")


def kitti(name, record=None, calib=None):
    src = os.path.join(oxts, "oxts")
    stamps = open(os.path.join(src, "timestamps.txt")).readlines()[:3]
    write(f"{name}/oxts/timestamps.txt", "".join(stamps))
    for i in range(3):
        text = open(os.path.join(src, "data", f"{i:010d}.txt")).read()
        write(f"{name}/oxts/data/{i:010d}.txt", record if (record and i == 1) else text)
    write(f"{name}/oxts/dataformat.txt", "lat lon alt ...\n")
    c = open(os.path.join(oxts, "calib_imu_to_velo.txt")).read()
    write(f"{name}/calib_imu_to_velo.txt", calib if calib else c)


good_record = open(os.path.join(oxts, "oxts", "data", "0000000001.txt")).read()
kitti("kitti_oxts_short", record=" ".join(good_record.split()[:29]) + "\n")
kitti("kitti_oxts_nan", record="nan " + " ".join(good_record.split()[1:]) + "\n")
kitti("kitti_calib_not_rotation",
      calib="R: 2 0 0 0 2 0 0 0 2\nT: 0 0 0\n")

# penalty_icp_pair: clouds and penalty files.
write("pair/good.pcd", good_pcd)
write("pair/empty.pcd", b"")
write("pair/text.pcd", b"not a pcd\n")
write("pair/bomb.pcd", bad_pcds["pcd_bomb"])
write("pair/truncated.pcd", bad_pcds["pcd_truncated"])
write("pair/f64.pcd", header(len(box), sizes="8 8 8")
      + b"".join(struct.pack("<3d", *p) for p in box))
ok = "0 0 0  0 0 0  0.01 0 0 0.01 0 0.04\n"
write("pair/pen_eleven.txt", ok + "1 2 3 4 5 6 7 8 9 10 11\n")
write("pair/pen_nan.txt", ok + "0 0 nan  0 0 0  0.01 0 0 0.01 0 0.04\n")
write("pair/pen_negative.txt", ok + "0 0 0  0 0 0  -1 0 0 0.01 0 0.04\n")
write("pair/pen_trailing.txt", ok + "0 0 0  0 0 0  0.01 0 0 0.01 0 0.04 7\n")
write("pair/pen_not_pd.txt", "0 0 0  0 0 0  1 2 0 1 0 1\n")
write("pair/pen_binary.txt", bytes(rng.getrandbits(8) for _ in range(200)))
PY
