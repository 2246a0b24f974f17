/**
 * \file penalty_file.h
 * \brief The penalty file of penalty_icp_pair: one penalty per line, '#' comments,
 *        `qx qy qz  px py pz  c_xx c_xy c_xz c_yy c_yz c_zz` (q in the target frame,
 *        p in the source frame, covariance upper triangle in m^2).
 */
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief One line of a penalty file; `where` is "path:line" for later messages. */
struct PenaltyRecord
{
  Eigen::Vector3d point_map;
  Eigen::Vector3d point_scan;
  Eigen::Matrix3d covariance; ///< symmetric, from the upper triangle
  std::string where;
};

/** \brief Reads a penalty file. Throws std::runtime_error "<path>:<line>: ..." for a
 * line without exactly 12 numbers, a value that is not a finite number, or a
 * covariance that is not symmetric positive definite (a variance <= 0 or a
 * correlation beyond 1), and "<path>: ..." when it cannot be read. */
std::vector<PenaltyRecord> readPenaltyFile(const std::string& path);

} // namespace io
} // namespace pcl_penalty_icp
