/**
 * \file simulate_dataset.h
 * \brief Writes a simulated dataset to disk through io::NativeDatasetWriter.
 *
 * \code
 * auto config = pcl_penalty_icp::sim::presetConfig("mini");
 * config.seed = 7;
 * config.every_n = 2;
 * const auto summary = pcl_penalty_icp::sim::simulateDataset(config, "/tmp/mini");
 * \endcode
 */
#pragma once

#include <pcl_penalty_icp/sim/simulation_config.h>

#include <cstdint>
#include <functional>
#include <string>

namespace pcl_penalty_icp {
namespace sim {

/** \brief What simulateDataset() produced. */
struct SimulationSummary
{
  std::string out_dir;
  std::string preset;
  std::uint64_t seed = 0;
  std::size_t scans_in_run = 0; ///< at the full lidar rate
  std::size_t scans_written = 0;
  std::size_t points_written = 0;
  std::size_t gnss_records = 0;
  std::size_t imu_records = 0;
  double duration_s = 0.0; ///< simulated time
  double route_length_m = 0.0;
  double elapsed_s = 0.0; ///< wall-clock generation time
  std::uintmax_t bytes_on_disk = 0;
};

/** \brief Called after each written scan with (done, total). */
using ProgressFn = std::function<void(std::size_t, std::size_t)>;

/** \brief Validates `config` (std::invalid_argument), simulates and writes the dataset
 * into `out_dir` (created; std::runtime_error from the writer on I/O failure).
 * Same config, same bytes. */
SimulationSummary simulateDataset(const SimulationConfig& config,
                                  const std::string& out_dir,
                                  const ProgressFn& progress = {});

} // namespace sim
} // namespace pcl_penalty_icp
