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

#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief One point in `stride` of every scan added (a fixed stride over the point
 * indices, so two runs over the same scans stack the same points), moved into the map
 * (ENU) frame by the scan's pose: a pose given to add(), or the run's final pose of
 * that scan (a mapper's outputs may move earlier poses, e.g. the map anchor or the
 * smoothed drift correction, so a scan is placed where the trajectory written at the
 * end puts it).
 *
 * \code
 * mapper::ScanStack stack(4);
 * mapper::RunOptions ro;
 * ro.on_scan = [&](const mapper::Mapper& m) { stack.add(m); };
 * const mapper::Mapper& m = ... (the run's mapper, after its last scan)
 * double sigma = eval::meanPlaneThickness(stack.cloud(m.trajectory()), 0.3, 20000);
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
   * ran), to be placed at its pose in the trajectory given to cloud(); nothing before
   * the first pose. */
  void add(const Mapper& mapper);

  /** \brief The stacked points: scans added with a pose at that pose, scans added from
   * a mapper at their pose in `trajectory` (that mapper's trajectory()).
   * \throws std::invalid_argument when `trajectory` is shorter than the scans added. */
  pcl::PointCloud<pcl::PointXYZ> cloud(const std::vector<io::StampedPose>& trajectory
                                       = {}) const;

private:
  struct Scan
  {
    pcl::PointCloud<pcl::PointXYZ> points; ///< scan frame, one in stride
    Eigen::Isometry3d pose;                ///< when index == npos
    std::size_t index;                     ///< into cloud()'s trajectory
  };
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  std::size_t stride_;
  std::vector<Scan> scans_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
