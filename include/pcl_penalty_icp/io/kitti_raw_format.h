/**
 * \file kitti_raw_format.h
 * \brief Parsers for the KITTI raw text formats: timestamps, OXTS records and the
 *        rigid calibration files (`calib_imu_to_velo.txt`), and the conversion of OXTS
 *        records into GNSS fixes and IMU samples.
 *
 * Reference: A. Geiger et al., "Vision meets Robotics: The KITTI Dataset", IJRR 2013
 * (dataformat.txt in every oxts folder names the 30 fields).
 */
#pragma once

#include <pcl_penalty_icp/io/enu.h>
#include <pcl_penalty_icp/io/frame.h>

#include <array>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief Parses a KITTI timestamp `YYYY-MM-DD HH:MM:SS.fffffffff` (fraction optional,
 * up to 9 digits) into seconds since 1970-01-01 (the clock is taken as UTC).
 * Throws std::runtime_error "<where>: ..." when malformed. */
double parseKittiTimestamp(const std::string& text, const std::string& where);

/** \brief Reads a timestamps file: one stamp per line, either a KITTI date-time or a
 * plain number of seconds. Throws naming the file and line when a line is malformed
 * or the stamps do not increase. */
std::vector<double> readTimestamps(const std::string& path);

/** \brief One OXTS record (one line of `oxts/data/NNNNNNNNNN.txt`). Angles in rad,
 * yaw is the true heading (0 = east, counter-clockwise positive). */
struct OxtsRecord
{
  std::array<double, 30> fields{};     ///< all 30 values in dataformat.txt order
  double lat = 0, lon = 0, alt = 0;    ///< deg, deg, m
  double roll = 0, pitch = 0, yaw = 0; ///< rad
  double pos_accuracy = 0;             ///< m (north/east accuracy)
  double vel_accuracy = 0;             ///< m/s
  int navstat = 0, numsats = 0, posmode = 0, velmode = 0, orimode = 0;
};

/** \brief Parses one OXTS line: exactly 30 finite numbers, a valid lat/lon, a
 * non-negative pos_accuracy and integral status fields. Throws
 * "<where>: expected 30 fields, found N", "<where>: latitude 91 deg is outside
 * [-90, 90]", ... */
OxtsRecord parseOxtsLine(const std::string& line, const std::string& where);

/** \brief Reads the `oxts_dir/data/NNNNNNNNNN.txt` records (sorted by name, one record
 * each) and `oxts_dir/timestamps.txt`; their counts must agree. Throws naming the file.
 */
void readOxtsFolder(const std::string& oxts_dir,
                    std::vector<OxtsRecord>& records,
                    std::vector<double>& stamps);

/** \brief GNSS fix of an OXTS record: position through `enu` (the first call sets the
 * origin), covariance diag(s^2, s^2, (2 s)^2) in the local ENU frame with
 * s = max(pos_accuracy, 0.01 m) (KITTI gives one horizontal accuracy; the vertical is
 * taken twice as large, the usual GNSS ratio), status from posmode. */
GnssFix oxtsToFix(const OxtsRecord& r, double stamp, EnuConverter& enu);

/** \brief IMU sample of an OXTS record: R_world_imu = Rz(yaw) Ry(pitch) Rx(roll) with
 * the world ENU and the true heading (no offset), standard deviations of the RT3003
 * specification (roll, pitch 0.03 deg, heading 0.1 deg). */
ImuSample oxtsToImu(const OxtsRecord& r, double stamp);

/** \brief Reads a KITTI rigid calibration file (`R:` 9 numbers row-major, `T:` 3
 * numbers; other keys ignored) as T_to_from, e.g. T_velo_imu for
 * calib_imu_to_velo.txt. Throws naming the file when R or T is missing or malformed
 * or R is not a rotation (within 1e-3; it is re-orthonormalised). */
Eigen::Isometry3d readKittiRigidCalib(const std::string& path);

} // namespace io
} // namespace pcl_penalty_icp
