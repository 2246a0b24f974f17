/**
 * \file native_format.h
 * \brief Private constants of the native dataset format shared by writer and reader.
 */
#pragma once

namespace pcl_penalty_icp {
namespace io {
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
} // namespace io
} // namespace pcl_penalty_icp
