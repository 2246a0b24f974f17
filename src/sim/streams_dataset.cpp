#include "number_text.h"
#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/native_dataset_writer.h>
#include <pcl_penalty_icp/sim/streams_dataset.h>

#include <filesystem>
#include <iomanip>
#include <sstream>

namespace fs = std::filesystem;

namespace pcl_penalty_icp {
namespace sim {

using detail::num;

StreamsDatasetSummary
writeStreamsDataset(const RealSequence& seq,
                    const StreamsConfig& config,
                    const std::string& out_dir,
                    const std::string& name,
                    const std::function<void(std::size_t, std::size_t)>& progress)
{
  config.validate();
  const double t0 = seq.stamps.front(), t1 = seq.stamps.back();
  const TrajectoryStreams streams
      = simulateStreams(seq.trajectory, t0, t1, config, seq.stamps);

  StreamsDatasetSummary summary;
  io::NativeDatasetWriter writer(out_dir);
  pcl::PointCloud<pcl::PointXYZI> scan;
  std::vector<float> point_time;
  for (std::size_t i = 0; i < seq.scan_files.size(); ++i) {
    io::loadScanFile(seq.scan_files[i], scan, point_time);
    writer.addScan(seq.stamps[i], scan, point_time);
    summary.points += scan.size();
    if (progress)
      progress(i + 1, seq.scan_files.size());
  }

  io::NativeDatasetContent c;
  c.name = name;
  c.preset = "trajectory_streams";
  c.seed = config.seed;
  c.extrinsics = config.extrinsics;
  c.imu_heading = config.imu.heading;
  c.sweep = seq.sweep;
  c.gnss = GnssModel::fixes(streams.gnss);
  c.imu = streams.imu;
  c.ground_truth = seq.ground_truth;
  const GnssConfig& g = config.gnss;
  auto& m = c.sensor;
  m["generator"] = "pcl_penalty_icp::sim::writeStreamsDataset";
  m["scans_source"] = fs::path(seq.scan_files.front()).parent_path().string();
  m["stamp_source"] = seq.stamp_source;
  m["ground_truth"] = seq.trajectory_kind;
  m["frames"] = "map = the ground truth's frame (z up, origin at the first scan); "
                "scan = lidar; R_world_imu = Rz(imu_yaw_offset) R_map_imu";
  m["gnss_status"] = std::to_string(static_cast<int>(g.grade->status));
  m["gnss_sigma_h_m"] = num(g.grade->sigma_h_m);
  m["gnss_sigma_v_m"] = num(g.grade->sigma_v_m);
  m["gnss_tau_s"] = num(g.grade->tau_s);
  m["gnss_error_model"] = "first-order Gauss-Markov per axis";
  m["gnss_rate_hz"] = num(g.rate_hz);
  m["gnss_outlier_probability"] = num(g.outlier_probability);
  m["gnss_dropout_rate_hz"] = num(g.dropout_rate_hz);
  m["imu_model"] = config.imu.heading == io::HeadingReference::True ? "INS" : "AHRS";
  m["imu_yaw_offset_deg"] = num(config.imu.yaw_offset_deg);
  m["imu_yaw_wander_deg"] = num(config.imu.yaw_wander_deg);
  m["imu_roll_pitch_sigma_deg"] = num(config.imu.roll_pitch_sigma_deg);
  m["imu_yaw_sigma_deg"] = num(config.imu.yaw_sigma_deg);
  m["imu_rate_hz"] = num(config.imu.rate_hz);
  writer.finish(c);

  summary.scans = seq.scan_files.size();
  summary.gnss = c.gnss.size();
  summary.imu = c.imu.size();
  for (const GnssSample& s : streams.gnss)
    summary.gnss_outliers += s.outlier;
  summary.duration_s = t1 - t0;
  return summary;
}

} // namespace sim
} // namespace pcl_penalty_icp
