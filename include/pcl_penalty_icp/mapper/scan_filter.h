/**
 * \file scan_filter.h
 * \brief The scan as the mapper uses it: non-finite points removed, range-cropped
 *        (PCL filters), and a voxel-grid copy for registration.
 */
#pragma once

#include <pcl_penalty_icp/mapper/mapper_config.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace pcl_penalty_icp {
namespace mapper {

struct FilteredScan
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr full;  ///< finite, within [min_range, max_range]
  pcl::PointCloud<pcl::PointXYZ>::Ptr voxel; ///< `full` through a voxel grid
  std::size_t raw_points = 0;                ///< points in the input (null: 0)
  std::size_t non_finite = 0;                ///< dropped as NaN/inf
};

/** \brief Reorders `cloud` in Morton order of cells of edge `cell` (m), so that
 * consecutive neighbour queries of its points read the same map cells. */
void sortByCells(pcl::PointCloud<pcl::PointXYZ>& cloud, double cell);

/** \brief Filters a scan by `config` (the voxel copy sorted by sortByCells, in cells
 * of twice `icp.max_correspondence_distance`; null or empty gives empty clouds). */
FilteredScan filterScan(const pcl::PointCloud<pcl::PointXYZI>::ConstPtr& scan,
                        const ScanConfig& config,
                        const IcpConfig& icp);

} // namespace mapper
} // namespace pcl_penalty_icp
