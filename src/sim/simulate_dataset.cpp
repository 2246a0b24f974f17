#include <pcl_penalty_icp/io/native_dataset_writer.h>
#include <pcl_penalty_icp/sim/simulate_dataset.h>
#include <pcl_penalty_icp/sim/simulation.h>

#include <chrono>
#include <filesystem>

namespace pcl_penalty_icp {
namespace sim {

SimulationSummary
simulateDataset(const SimulationConfig& config,
                const std::string& out_dir,
                const ProgressFn& progress)
{
  const auto start = std::chrono::steady_clock::now();
  const Simulation sim(config);
  const std::vector<std::size_t> written = sim.writtenScans();

  SimulationSummary summary;
  summary.out_dir = out_dir;
  summary.preset = config.preset;
  summary.seed = config.seed;
  summary.scans_in_run = sim.numScans();
  summary.duration_s = sim.trajectory().duration();
  summary.route_length_m = sim.route().length();

  io::NativeDatasetWriter writer(out_dir);
  io::NativeDatasetContent content;
  content.name = config.name.empty() ? "sim_" + config.preset : config.name;
  content.preset = config.preset;
  content.seed = config.seed;
  content.extrinsics = sim.extrinsics();
  content.enu_origin_lat_lon_alt = config.enu_origin_lat_lon_alt;
  content.sensor = sim.sensorNotes(written);
  // The lidar (lidar.h): clockwise from azimuth 0, the stamp at the start of the
  // revolution. Without distortion the scans are instantaneous: nothing to declare.
  if (config.motion_distortion) {
    content.sweep.stamp = io::SweepTiming::Stamp::Start;
    content.sweep.clockwise = true;
    content.sweep.period = 1.0 / config.lidar.rate_hz;
    content.sweep.start_azimuth = 0.0;
  }

  std::vector<double> stamps;
  for (std::size_t k = 0; k < written.size(); ++k) {
    const std::size_t i = written[k];
    const double stamp = sim.scanStamp(i);
    const LidarScan scan = sim.scan(i);
    writer.addScan(stamp, scan.cloud, scan.point_time);
    io::StampedPose gt;
    gt.stamp = stamp;
    gt.pose = sim.T_map_scan(stamp);
    content.ground_truth.push_back(gt);
    stamps.push_back(stamp);
    summary.points_written += scan.cloud.size();
    if (progress)
      progress(k + 1, written.size());
  }
  content.gnss = GnssModel::fixes(sim.gnss());
  content.imu = sim.imu(stamps);
  summary.scans_written = written.size();
  summary.gnss_records = content.gnss.size();
  summary.imu_records = content.imu.size();
  writer.finish(content);

  std::error_code ec;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(out_dir, ec))
    if (entry.is_regular_file(ec))
      summary.bytes_on_disk += entry.file_size(ec);
  summary.elapsed_s
      = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

} // namespace sim
} // namespace pcl_penalty_icp
