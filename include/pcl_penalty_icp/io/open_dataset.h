/**
 * \file open_dataset.h
 * \brief Opens any supported recording, picking the reader by what it finds.
 */
#pragma once

#include <pcl_penalty_icp/io/dataset.h>
#include <pcl_penalty_icp/io/rosbag_dataset.h>

#include <optional>
#include <string>

namespace pcl_penalty_icp {
namespace io {

/** \brief Options of openDataset (each reader takes the ones it knows). */
struct OpenDatasetOptions
{
  RosbagOptions bag;        ///< topics of a ROS bag
  double scan_period = 0.1; ///< s, stamps of a scan folder without timestamps.txt
  /// ENU origin for KITTI raw and bags (default: the first fix).
  std::optional<Eigen::Vector3d> enu_origin;
};

/** \brief Opens `path` with the first reader whose layout matches:
 *  1. a file starting with "#ROSBAG V2.0": RosbagDataset;
 *  2. a folder with manifest.yaml: NativeDataset;
 *  3. a folder with oxts/data: KittiRawDataset (scans optional);
 *  4. a folder holding .bin or .pcd scans, or velodyne_points/data with them:
 *     ScanFolderDataset.
 * Throws std::runtime_error naming `path` when it does not exist, is an empty
 * folder, an unfinished native dataset (scans.csv without manifest.yaml), or
 * nothing above; and whatever the chosen reader throws. Print info().summary() to say
 * what was found. */
Dataset::Ptr openDataset(const std::string& path,
                         const OpenDatasetOptions& options = {});

} // namespace io
} // namespace pcl_penalty_icp
