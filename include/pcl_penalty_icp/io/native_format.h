/**
 * \file native_format.h
 * \brief The project's own dataset format (the simulator writes it, the mapper
 *        reads it): its on-disk layout, file names and the content it holds.
 *
 * Layout of a dataset folder DIR (all text files UTF-8, '#' starts a comment line):
 *  - DIR/manifest.yaml   format name + version, dataset name, preset, seed, counts,
 *                        extrinsics (T_scan_imu as 4x4 row-major, gnss_lever_arm_scan),
 *                        optional enu_origin [lat, lon, alt], optional imu_heading
 *                        (`magnetic`, the default when absent, or `true`), free-form
 *                        `sensor` map, optional `sweep` {stamp: none|start|middle|end,
 *                        clockwise, period (s), start_azimuth_deg} (SweepTiming;
 *                        absent: none, the scans carry point times or are not
 *                        distorted).
 *  - DIR/scans.csv       `index,stamp,file` one row per scan (file relative to DIR).
 *  - DIR/scans/NNNNNN.pcd binary PCD, fields x y z intensity [t] (t: s from stamp).
 *  - DIR/gnss.csv        `stamp,e,n,u,c_ee,c_en,c_eu,c_nn,c_nu,c_uu,status`
 *                        (ENU metres, covariance m^2, status as io::GnssStatus int;
 *                        the reader derives GnssFix::lat_lon_alt from enu_origin).
 *  - DIR/imu.csv         `stamp,qw,qx,qy,qz,sd_roll,sd_pitch,sd_yaw`
 *                        (R_world_imu, standard deviations in rad).
 *  - DIR/groundtruth.tum optional, T_map_scan per scan in TUM format
 *                        (`stamp tx ty tz qx qy qz qw`).
 * Every file is written atomically (temporary file, then rename).
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>
#include <pcl_penalty_icp/io/heading_reference.h>
#include <pcl_penalty_icp/io/trajectory_io.h> // StampedPose

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief File names, headers and version of the format, shared by writer and
 * reader. */
namespace native {

constexpr const char* kFormatName = "pcl_penalty_icp_dataset";
constexpr int kFormatVersion = 1;
constexpr const char* kManifest = "manifest.yaml";
constexpr const char* kScans = "scans.csv";
constexpr const char* kGnss = "gnss.csv";
constexpr const char* kImu = "imu.csv";
constexpr const char* kGroundTruth = "groundtruth.tum";
constexpr const char* kScanDir = "scans";
constexpr const char* kScansHeader = "index,stamp,file";
constexpr const char* kGnssHeader = "stamp,e,n,u,c_ee,c_en,c_eu,c_nn,c_nu,c_uu,status";
constexpr const char* kImuHeader = "stamp,qw,qx,qy,qz,sd_roll,sd_pitch,sd_yaw";

} // namespace native

/** \brief Everything that goes into a native dataset besides the scans, for the
 * writer. */
struct NativeDatasetContent
{
  std::string name;
  std::string preset;
  std::uint64_t seed = 0;
  Extrinsics extrinsics;
  std::optional<Eigen::Vector3d> enu_origin_lat_lon_alt;
  /// Written as `imu_heading` when set; readers take an absent key as Magnetic.
  std::optional<HeadingReference> imu_heading;
  std::map<std::string, std::string> sensor; ///< free-form key/value sensor notes
  SweepTiming sweep; ///< written as `sweep` unless its stamp is None
  std::vector<GnssFix> gnss;
  std::vector<ImuSample> imu;
  std::vector<StampedPose> ground_truth; ///< may be empty
};

} // namespace io
} // namespace pcl_penalty_icp
