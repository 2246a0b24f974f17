/**
 * \file stacked_scans.h
 * \brief bench_real's crispness on the same points for every run: the raw scans of a
 *        dataset (every `stride`-th point within a range band, fixed once) stacked at
 *        a run's poses, judged by the eval library's plane sigma and mean map entropy.
 */
#pragma once

#include <pcl_penalty_icp/io/dataset.h>
#include <pcl_penalty_icp/io/trajectory_io.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace bench_real {

/** \brief The selected raw points of every scan, in the scan frame. */
class StackedScans
{
public:
  /** \brief Reads the first `max_scans` scans of `dataset` (0: all); keeps every
   * `stride`-th point with a range in [min_range, max_range] m (the ego vehicle's own
   * returns and the sparse far field left out). */
  StackedScans(const pcl_penalty_icp::io::Dataset& dataset,
               int stride,
               double min_range,
               double max_range,
               std::size_t max_scans = 0);

  /** \brief Crispness of the scans stacked at `poses` (T_map_scan, matched to the
   * scans by stamp within 1 ms). Throws std::runtime_error when a scan has no pose
   * (every run must place every scan, or the points would differ). */
  struct Crispness
  {
    double plane_sigma_m = 0.0; ///< mean sqrt(l1) of planar 0.3 m neighbourhoods
    double entropy = 0.0;       ///< mean map entropy, 0.3 m
    std::size_t points = 0;
  };
  Crispness judge(const std::vector<pcl_penalty_icp::io::StampedPose>& poses,
                  std::size_t samples) const;

  std::size_t
  size() const
  {
    return scans_.size();
  }

private:
  std::vector<double> stamps_;
  std::vector<pcl::PointCloud<pcl::PointXYZ>> scans_;
};

/** \brief Median and 99th percentile of the `time_total_ms` column of a run's
 * scans.csv. Throws std::runtime_error naming the file. */
std::pair<double, double> scanTimes(const std::string& scans_csv);

} // namespace bench_real
