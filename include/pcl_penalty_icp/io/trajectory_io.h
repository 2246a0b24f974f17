/**
 * \file trajectory_io.h
 * \brief Trajectory files that evo and the usual tools read: TUM
 *        (`stamp tx ty tz qx qy qz qw`) and KITTI poses (12 numbers, row-major 3x4).
 */
#pragma once

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief A stamped pose T_map_scan (TUM row). */
struct StampedPose
{
  double stamp = 0.0; ///< s
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/** \brief Reads a TUM trajectory: one `stamp tx ty tz qx qy qz qw` per line, '#'
 * comments and blank lines skipped. Throws std::runtime_error naming the file and
 * line for a wrong field count, a bad number, a non-unit quaternion (|q| off by more
 * than 1e-2) or stamps that do not increase. */
std::vector<StampedPose> readTum(const std::string& path);

/** \brief Writes a TUM trajectory atomically (shortest round-trip number text,
 * quaternion with qw >= 0). Throws std::runtime_error on failure. */
void writeTum(const std::string& path, const std::vector<StampedPose>& poses);

/** \brief Reads a KITTI pose file: 12 numbers per line, the first three rows of the
 * 4x4 pose in row-major order. The rotation must be orthonormal within 1e-3; it is
 * re-orthonormalised. Throws std::runtime_error naming the file and line. */
std::vector<Eigen::Isometry3d> readKittiPoses(const std::string& path);

/** \brief Writes a KITTI pose file atomically. */
void writeKittiPoses(const std::string& path,
                     const std::vector<Eigen::Isometry3d>& poses);

/** \brief Writes the poses of a stamped trajectory as a KITTI pose file (stamps are
 * dropped: KITTI keeps them in a separate times file). */
void writeKittiPoses(const std::string& path, const std::vector<StampedPose>& poses);

} // namespace io
} // namespace pcl_penalty_icp
