/**
 * \file scan_files.h
 * \brief Private helpers of the file-based readers: the scan files (.bin / .pcd) of a
 *        folder, and frame assembly.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>

#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

/** \brief Sorted paths of the regular `.bin` and `.pcd` files directly in `dir`.
 * Throws std::runtime_error naming `dir` when both kinds are present (ambiguous). */
std::vector<std::string> listScanFiles(const std::string& dir);

/** \brief Loads scan `file` and synchronises GNSS (interpolateFix) and IMU
 * (interpolateImu) to `stamp`. */
Frame loadFrame(std::size_t index,
                double stamp,
                const std::string& file,
                const std::vector<GnssFix>& gnss,
                const std::vector<ImuSample>& imu);

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
