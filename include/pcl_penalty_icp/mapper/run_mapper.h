/**
 * \file run_mapper.h
 * \brief Maps a whole dataset and writes the results (what `penalty_mapper`
 * runs). Progress display and Ctrl-C handling belong to the caller (see
 *        pcl_penalty_icp/app): the run reports progress through a callback and
 * stops on a flag.
 */
#pragma once

#include <pcl_penalty_icp/io/dataset.h>
#include <pcl_penalty_icp/mapper/mapper.h>
#include <pcl_penalty_icp/mapper/mapper_outputs.h>

#include <atomic>
#include <functional>
#include <ostream>
#include <string>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief Where a run is, reported after every scan and once at the end. */
struct RunProgress
{
  std::size_t done = 0;  ///< scans mapped so far
  std::size_t total = 0; ///< scans the run will map (when not stopped)
  double elapsed_s = 0.0;
  std::size_t map_points = 0;
  std::size_t fallbacks = 0;
  bool finished = false; ///< the last report: the loop ended (done, stopped or empty)
};

struct RunOptions
{
  std::size_t every_n = 1;   ///< map one scan in N
  std::size_t first = 0;     ///< first scan index
  std::size_t max_scans = 0; ///< stop after this many mapped scans (0: all)
  /// Estimate the heading offset from the dataset's whole GNSS/IMU streams
  /// before mapping (first prior.heading_estimation_distance of forward track). Off:
  /// online.
  bool heading_from_streams = true;
  bool write_map = true;       ///< map.pcd (the largest output)
  std::ostream* log = nullptr; ///< messages (null: std::cerr)
  /// Called after every scan and once when the loop ends (none when empty).
  std::function<void(const RunProgress&)> on_progress;
  /// Called after every processed scan with the mapper (e.g. to stack
  /// Mapper::lastScan() at trajectory().back()).
  std::function<void(const Mapper&)> on_scan;
  /// Stop request, checked between scans (e.g. app::SigintStop::flag(), or a
  /// test's).
  const std::atomic<bool>* stop = nullptr;
};

/** \brief Maps `dataset` and writes into `out_dir` (see writeMapperOutputs). On
 * `stop` it stops after the current scan and still writes everything mapped so
 * far (summary.interrupted; summary.txt says `complete no` and where it stopped).
 * Implausible inputs (SanityChecks) are logged and listed in summary.warnings. Throws
 * std::runtime_error for I/O errors (reading a frame or writing a file) naming the
 * file. */
RunSummary runMapper(const io::Dataset& dataset,
                     const MapperConfig& config,
                     const std::string& out_dir,
                     const RunOptions& options = {});

} // namespace mapper
} // namespace pcl_penalty_icp
