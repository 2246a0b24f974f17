/**
 * \file scan_stack.h
 * \brief The scans of a run stacked at the run's poses: a crispness measure on the
 *        same points for every run (the map's epsilon insertion keeps different
 *        points in different runs; the scans do not).
 */
#pragma once

#include <pcl_penalty_icp/mapper/mapper.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief One point in `stride` of every scan added (a fixed stride over the point
 * indices, so two runs over the same scans stack the same points), moved into the map
 * (ENU) frame by the scan's pose.
 *
 * \code
 * mapper::ScanStack stack(4);
 * mapper::RunOptions ro;
 * ro.on_scan = [&](const mapper::Mapper& m) { stack.add(m); };
 * mapper::runMapper(dataset, config, out_dir, ro);
 * double sigma = eval::meanPlaneThickness(stack.cloud(), 0.3, 20000);
 * \endcode */
class ScanStack
{
public:
  /** \throws std::invalid_argument when stride is 0. */
  explicit ScanStack(std::size_t stride = 1);

  /** \brief Adds `scan` (scan frame) at `T_map_scan`. */
  void add(const pcl::PointCloud<pcl::PointXYZ>& scan,
           const Eigen::Isometry3d& T_map_scan);

  /** \brief Adds the mapper's last scan (Mapper::lastScan(), deskewed when deskew
   * ran) at its last pose; nothing before the first pose. */
  void add(const Mapper& mapper);

  const pcl::PointCloud<pcl::PointXYZ>&
  cloud() const
  {
    return cloud_;
  }

private:
  std::size_t stride_;
  pcl::PointCloud<pcl::PointXYZ> cloud_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
