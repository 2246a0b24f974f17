/**
 * \file scan_files.h
 * \brief Private helper of the file-based readers: the scan files (.bin / .pcd) of a
 *        folder.
 */
#pragma once

#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

/** \brief Sorted paths of the regular `.bin` and `.pcd` files directly in `dir`.
 * Throws std::runtime_error naming `dir` when both kinds are present (ambiguous). */
std::vector<std::string> listScanFiles(const std::string& dir);

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
