#!/usr/bin/env python3
"""Writes the seed corpora under corpus/<target>/ (each seed < 64 KB) from the shared
data and small hand-made inputs.  make_seeds.py SHARED_DATA_DIR"""
import os
import struct
import sys

shared = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))


def seed(target, name, data):
    d = os.path.join(here, "corpus", target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    assert len(data) < 65536, (target, name, len(data))
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def pcd_header(fields, sizes, types, n, data):
    return ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
            f"FIELDS {' '.join(fields)}\nSIZE {' '.join(map(str, sizes))}\n"
            f"TYPE {' '.join(types)}\nCOUNT {' '.join('1' for _ in fields)}\n"
            f"WIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n")


# PCD: the shared ascii clouds, binary ones of each field layout, and float64.
for name in ("bun4.pcd",):
    seed("pcd", name, open(os.path.join(shared, "registration", name), "rb").read())
pts = [(0.5 * i, 1.0 - i, 0.25 * i, 3.0 * i, 0.001 * i) for i in range(20)]
seed("pcd", "xyzit_binary.pcd",
     pcd_header("x y z intensity t".split(), [4] * 5, "FFFFF", 20, "binary").encode()
     + b"".join(struct.pack("<5f", *p) for p in pts))
seed("pcd", "xyz_f64_binary.pcd",
     pcd_header("x y z".split(), [8] * 3, "FFF", 20, "binary").encode()
     + b"".join(struct.pack("<3d", *p[:3]) for p in pts))
seed("pcd", "xyzi_u8_ascii.pcd",
     pcd_header("x y z intensity".split(), [4, 4, 4, 1], "FFFU", 20, "ascii")
     + "".join(f"{p[0]} {p[1]} {p[2]} {i}\n" for i, p in enumerate(pts)))
seed("pcd", "empty.pcd", pcd_header("x y z".split(), [4] * 3, "FFF", 0, "binary"))
comp = os.path.join(here, "corpus", "pcd", "xyz_compressed.pcd")
if os.path.exists(comp):
    pass  # made once with pcl_convert_pcd_ascii_binary (mode 2), kept as it is

# KITTI .bin: the first points of a real scan, and one point.
velo = os.path.join(shared, "kitti360_0000_3000-3029", "velodyne_points", "data",
                    "0000003000.bin")
seed("kitti_bin", "kitti360_64pts.bin", open(velo, "rb").read()[: 64 * 16])
seed("kitti_bin", "one.bin", struct.pack("<4f", 1.0, 2.0, 3.0, 0.5))

# OXTS: a real record and a timestamps file.
oxts = os.path.join(shared, "kitti_raw_2011_09_26_drive_0001_oxts", "oxts")
seed("oxts", "record.txt", open(os.path.join(oxts, "data", "0000000000.txt")).read())
seed("oxts", "timestamps.txt",
     "".join(open(os.path.join(oxts, "timestamps.txt")).readlines()[:5]))
seed("oxts", "float_stamps.txt", "0.0\n0.1\n0.2\n")

# Native CSV streams and a TUM trajectory.
seed("native_csv", "gnss.csv",
     "stamp,e,n,u,c_ee,c_en,c_eu,c_nn,c_nu,c_uu,status\n"
     "0,1.5,2.5,0.1,0.01,0,0,0.01,0,0.04,2\n0.1,1.6,2.4,0.1,0.01,0,0,0.01,0,0.04,1\n"
     "0.2,nan,2.4,0.1,0.01,0,0,0.01,0,0.04,-1\n")
seed("native_csv", "imu.csv",
     "stamp,qw,qx,qy,qz,sd_roll,sd_pitch,sd_yaw\n0,1,0,0,0,0.001,0.001,0.002\n"
     "0.01,0.7071067811865476,0,0,0.7071067811865476,0.001,0.001,0.002\n")
seed("native_csv", "traj.tum", "0 1 2 3 0 0 0 1\n0.1 1.1 2 3 0 0 0.7071068 0.7071068\n")

# Native manifest, as the writer emits it.
seed("native_manifest", "manifest.yaml",
     "# pcl_penalty_icp dataset manifest\nformat: pcl_penalty_icp_dataset\nversion: 1\n"
     "name: forest\npreset: small\nseed: 7\n"
     "counts:\n  scans: 0\n  gnss: 0\n  imu: 0\n  ground_truth: 0\n"
     "extrinsics:\n  T_scan_imu: [1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1, 0.2, 0, 0, 0, 1]\n"
     "  gnss_lever_arm_scan: [0, 0.5, 1]\n"
     "enu_origin: [48.1, 11.5, 520]\nsensor:\n  lidar: RS-16\n")
seed("native_manifest", "minimal.yaml", "format: pcl_penalty_icp_dataset\nversion: 1\n")

# Penalty file.
seed("penalty_file", "two.txt",
     "# q p covariance\n1 2 3  1 2 3  0.01 0 0 0.01 0 0.04\n"
     "0 0 0  0.1 0.2 0.3  1 0.5 0 1 0 1\n")

# PointCloud2 layout + data, little-endian as fuzz_ros_conversions reads it.
def cloud(width, height, step, row_step, fields, data):
    b = struct.pack("<4IBB", width, height, step, row_step, 0, len(fields))
    for name_index, offset, datatype in fields:
        b += struct.pack("<BIB", name_index, offset, datatype)
    return b + data


xyz = [(0, 0, 7), (1, 4, 7), (2, 8, 7)]
seed("ros_conversions", "xyz_4pts.bin",
     cloud(4, 1, 12, 48, xyz, b"".join(struct.pack("<3f", *p[:3]) for p in pts[:4])))
seed("ros_conversions", "xyzit_2x2.bin",
     cloud(2, 2, 20, 40, xyz + [(3, 12, 7), (4, 16, 6)],
           b"".join(struct.pack("<4fI", *p[:4], 1000 * i) for i, p in enumerate(pts[:4]))))
seed("ros_conversions", "wrap32.bin", cloud(65536, 1, 65536, 0, xyz, b""))

# sensor_msgs in ROS 1 wire format, after a selector byte (0 PointCloud2, 1 NavSatFix,
# 2 Imu), as fuzz_ros_wire reads them.
def ros_string(v):
    return struct.pack("<I", len(v)) + v.encode()


def ros_header(frame):
    return struct.pack("<3I", 7, 100, 5000) + ros_string(frame)


def wire_cloud(width, height, step, fields, data):
    b = ros_header("velodyne") + struct.pack("<2I", height, width)
    b += struct.pack("<I", len(fields))
    for name, offset, datatype in fields:
        b += ros_string(name) + struct.pack("<IBI", offset, datatype, 1)
    b += struct.pack("<BII", 0, step, step * width)
    return b"\x00" + b + struct.pack("<I", len(data)) + data + b"\x01"


wire_xyz = [("x", 0, 7), ("y", 4, 7), ("z", 8, 7)]
seed("ros_wire", "cloud_xyz_4pts.bin",
     wire_cloud(4, 1, 12, wire_xyz, b"".join(struct.pack("<3f", *p[:3]) for p in pts[:4])))
seed("ros_wire", "cloud_xyzit_2x2.bin",
     wire_cloud(2, 2, 20, wire_xyz + [("intensity", 12, 7), ("t", 16, 6)],
                b"".join(struct.pack("<4fI", *p[:4], 1000 * i) for i, p in enumerate(pts[:4]))))
seed("ros_wire", "navsatfix.bin",
     b"\x01" + ros_header("gps") + struct.pack("<bH", 2, 1)
     + struct.pack("<3d", 48.0001, 11.0002, 512.0)
     + struct.pack("<9d", 0.0004, 0, 0, 0, 0.0004, 0, 0, 0, 0.0016) + b"\x02")
seed("ros_wire", "imu.bin",
     b"\x02" + ros_header("imu") + struct.pack("<4d", 0.0, 0.0, 0.38268343, 0.92387953)
     + struct.pack("<9d", *([1e-5, 0, 0, 0, 1e-5, 0, 0, 0, 1e-4]))
     + struct.pack("<3d", 0, 0, 0.1) + struct.pack("<9d", *([0] * 9))
     + struct.pack("<3d", 0, 0, 9.81) + struct.pack("<9d", *([0] * 9)))
# A lying data length (4 GB) after a valid layout: refused before any allocation.
seed("ros_wire", "cloud_lying_length.bin",
     wire_cloud(4, 1, 12, wire_xyz, b"")[:-5] + struct.pack("<I", 0xFFFFFFF0) + b"\x01")

# Mapper configuration: the sections, and the former flat keys (refused, each naming its
# new key).
seed("mapper_config", "keys.yaml",
     "mode: penalty\nscan:\n  min_range: 1.0\n  max_range: 80\n  voxel_leaf: 0.2\n"
     "map:\n  epsilon: 0.1\n  r_max: 50\n  gaussian_k: 12\n"
     "map_index: {type: incremental, rebuild_distance: 3}\n"
     "icp:\n  max_iterations: 30\n  cost_mode: point-to-plane\n"
     "  robust_kernel: {type: huber, scale: 3}\n"
     "prior: {gnss_max_sigma: 0.5}\ngate: {sigmas: 5, max_rejections: 3}\n"
     "penalties:\n  attitude:\n    gravity_arm: 10\n    heading_stddev: 0.05\n"
     "  gnss_covariance_scale: 1\nfallback: {max_translation: 3}\n"
     "parallelism: {threads: 1}\n")
seed("mapper_config", "flat.yaml",
     "mode: penalty\ncost_mode: plane\nmin_range: 1.0\nmax_range: 80\nvoxel_leaf: 0.2\n"
     "epsilon: 0.1\nr_max: 50\ngaussian_k: 12\nicp_max_iterations: 30\n"
     "attitude:\n  gravity_arm: 10\n  heading_stddev: 0.05\n"
     "robust_kernel: {type: huber, scale: 3}\n")
seed("mapper_config", "empty.yaml", "{}\n")
