/**
 * \file pcd_check.h
 * \brief Private: the checks a PCD file passes before PCL's reader sees it, and the
 *        conversion of the blob PCL returns into a scan (any numeric field type).
 */
#pragma once

#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

/** \brief What the header of a checked PCD says. */
struct PcdLayout
{
  std::uint64_t points = 0;     ///< POINTS (= WIDTH * HEIGHT)
  std::uint64_t point_size = 0; ///< bytes per point, sum of SIZE * COUNT
  std::string data;             ///< ascii, binary or binary_compressed
};

/** \brief Checks the header of the PCD file `path` and that its body holds exactly
 * what the header says (file size for binary, the LZF sizes for binary_compressed,
 * lines and values for ascii), reading no more than the header and the body's sizes.
 * x, y and z must be float32 or float64 fields of count 1. Throws
 * std::runtime_error "<path>: broken PCD file: <reason>". */
PcdLayout checkPcdFile(const std::string& path);

/** \brief Fills `scan` (x y z, intensity when present, else 0) and `point_time` (the
 * field `t`, empty without it) from a blob, converting any numeric field type. NaN
 * coordinates (PCL's invalid point) are kept; an infinite coordinate, or one beyond
 * `max_abs_coordinate`, throws naming `path` and the point index. */
void blobToScan(const pcl::PCLPointCloud2& blob,
                const std::string& path,
                double max_abs_coordinate,
                pcl::PointCloud<pcl::PointXYZI>& scan,
                std::vector<float>& point_time);

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
