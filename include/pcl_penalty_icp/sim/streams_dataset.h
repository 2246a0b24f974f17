/**
 * \file streams_dataset.h
 * \brief Writes a native dataset (io::NativeDatasetWriter) from real scans, their
 *        ground truth and GNSS/IMU streams generated from it (trajectory_streams.h).
 *
 * The dataset holds copies of the scans (binary PCD), gnss.csv with the reported
 * covariance and status, imu.csv, groundtruth.tum (T_map_scan per scan), and a
 * manifest with the extrinsics (T_scan_imu, the antenna lever arm), `imu_heading`
 * (true for an INS, magnetic for an AHRS) and the generator's settings under
 * `sensor`. Same inputs and seed, same bytes.
 */
#pragma once

#include <pcl_penalty_icp/sim/real_sequence.h>
#include <pcl_penalty_icp/sim/trajectory_streams.h>

#include <cstddef>
#include <functional>
#include <string>

namespace pcl_penalty_icp {
namespace sim {

/** \brief What was written. */
struct StreamsDatasetSummary
{
  std::size_t scans = 0, points = 0, gnss = 0, imu = 0, gnss_outliers = 0;
  double duration_s = 0.0;
};

/** \brief Writes `seq` with streams from `config` into `out_dir` (named `name`);
 * `progress(done, total)` after each scan when given. Throws std::runtime_error naming
 * the file that cannot be read or written, std::invalid_argument for a bad config. */
StreamsDatasetSummary
writeStreamsDataset(const RealSequence& seq,
                    const StreamsConfig& config,
                    const std::string& out_dir,
                    const std::string& name,
                    const std::function<void(std::size_t, std::size_t)>& progress = {});

} // namespace sim
} // namespace pcl_penalty_icp
