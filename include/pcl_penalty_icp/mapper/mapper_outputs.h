/**
 * \file mapper_outputs.h
 * \brief The files a mapping run leaves: map.pcd, trajectory.tum, scans.csv and
 *        summary.txt.
 */
#pragma once

#include <pcl_penalty_icp/mapper/mapper.h>

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief What a mapping run did (summary.txt). */
struct RunSummary
{
  std::string out_dir;
  std::string mode;
  std::size_t scans_in_dataset = 0;
  std::size_t scans_processed = 0;
  std::size_t fallbacks = 0;
  std::size_t skipped = 0;
  std::size_t map_points = 0;
  std::size_t map_bytes = 0;
  double bytes_per_point = 0.0;
  bool heading_offset_known = false;
  double heading_offset_deg = 0.0;
  /// m, ENU: where the map frame lies (Mapper::mapOffset()).
  Eigen::Vector3d map_offset = Eigen::Vector3d::Zero();
  /// The outputs' placement (Mapper::outputDrift()) and, for `rigid`, the fitted
  /// turn about the vertical, its sigma and the fixes it was fitted to
  /// (Mapper::outputAlignment()).
  std::string output_drift = "none";
  double alignment_yaw_deg = 0.0;
  double alignment_yaw_sigma_deg = 0.0;
  std::size_t alignment_fixes = 0;
  double elapsed_s = 0.0;
  double median_time_per_scan_ms = 0.0;
  double mean_time_per_scan_ms = 0.0;
  /// Stopped by a stop request (summary.txt: complete no) before mapping all scans.
  bool interrupted = false;
  /// The dataset index of the first scan not mapped when interrupted.
  std::size_t stopped_at_index = 0;
  /// Implausible but legal inputs (SanityChecks), one line each.
  std::vector<std::string> warnings;
  std::string map_path, trajectory_path, scans_csv_path, summary_path;

  /** \brief The summary.txt text. */
  std::string text() const;
};

/** \brief scans.csv: one row per processed scan (index, stamp, points in scan, points
 * in cut map, map size, ICP iterations, residual, time per stage, fallback flag and
 * reason). */
std::string scansCsv(const Mapper& mapper);

/** \brief Writes the outputs of `mapper` into `out_dir` (created), each atomically:
 * map.pcd (binary, x y z normal curvature; not written for an empty map or when
 * `write_map` is false), trajectory.tum (T_map_scan, TUM/evo), scans.csv and
 * summary.txt; fills the map and timing fields and the paths of `summary`. Throws
 * std::runtime_error naming the file that could not be written. */
void writeMapperOutputs(const Mapper& mapper,
                        const std::string& out_dir,
                        bool write_map,
                        RunSummary& summary);

} // namespace mapper
} // namespace pcl_penalty_icp
