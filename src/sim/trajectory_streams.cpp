#include <pcl_penalty_icp/sim/trajectory_streams.h>

#include <pcl_penalty_icp/io/trajectory_plane.h>

#include <algorithm>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace sim {

GnssGrade
receiverGrade(const std::string& name)
{
  GnssGrade g;
  if (name == "rtk") {
    g = {io::GnssStatus::Fixed, 0.02, 0.04, 30.0};
  } else if (name == "float") {
    g = {io::GnssStatus::Float, 0.4, 0.8, 30.0};
  } else if (name == "single") {
    g = {io::GnssStatus::Single, 1.5, 3.0, 40.0};
  } else {
    throw std::invalid_argument("unknown receiver grade '" + name
                                + "' (known: rtk, float, single)");
  }
  return g;
}

GnssConfig
StreamsConfig::defaultGnss()
{
  GnssConfig c;
  c.grade = receiverGrade("rtk");
  c.outlier_probability = 0.0;
  c.dropout_rate_hz = 0.0;
  return c;
}

void
StreamsConfig::validate() const
{
  if (!gnss.grade)
    throw std::invalid_argument("sim::StreamsConfig: gnss.grade must be set");
  gnss.validate();
  imu.validate();
}

Eigen::Isometry3d
interpolatePose(const std::vector<io::StampedPose>& trajectory, double stamp)
{
  constexpr double kSlack = 1e-9;
  if (trajectory.empty() || stamp < trajectory.front().stamp - kSlack
      || stamp > trajectory.back().stamp + kSlack)
    throw std::out_of_range(
        "stamp " + std::to_string(stamp) + " s is outside the trajectory ("
        + (trajectory.empty() ? std::string("empty")
                              : std::to_string(trajectory.front().stamp) + " .. "
                                    + std::to_string(trajectory.back().stamp) + " s")
        + ")");
  const auto it = std::lower_bound(
      trajectory.begin(),
      trajectory.end(),
      stamp,
      [](const io::StampedPose& p, double t) { return p.stamp < t; });
  if (it == trajectory.end())
    return trajectory.back().pose;
  if (it->stamp == stamp || it == trajectory.begin())
    return it->pose;
  const io::StampedPose& a = *(it - 1);
  const io::StampedPose& b = *it;
  const double u = (stamp - a.stamp) / (b.stamp - a.stamp);
  const Eigen::Quaterniond qa(a.pose.linear()), qb(b.pose.linear());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = qa.slerp(u, qb).normalized().toRotationMatrix();
  T.translation() = (1.0 - u) * a.pose.translation() + u * b.pose.translation();
  return T;
}

TrajectoryStreams
simulateStreams(const std::vector<io::StampedPose>& T_map_scan,
                double t0,
                double t1,
                const StreamsConfig& config,
                const std::vector<double>& scan_stamps)
{
  config.validate();
  if (!(t1 >= t0))
    throw std::invalid_argument("simulateStreams: t1 < t0");
  // Both ends checked first, so a short trajectory fails before any work.
  interpolatePose(T_map_scan, t0);
  interpolatePose(T_map_scan, t1);
  const Eigen::Vector3d lever = config.extrinsics.gnss_lever_arm_scan;
  const Eigen::Matrix3d R_scan_imu = config.extrinsics.T_scan_imu.linear();

  TrajectoryStreams out;
  const GnssModel gnss(config.gnss, config.seed);
  out.gnss = gnss.simulate(
      t0,
      t1,
      [&](double t) { return Eigen::Vector3d(interpolatePose(T_map_scan, t) * lever); },
      {});
  if (!config.ground_truth_height) {
    // The plane's height is the localization's assumption, not a measurement: the
    // fixes keep their value and report no information along its normal.
    const Eigen::Vector3d n = io::fitTrajectoryPlane(T_map_scan).normal;
    const Eigen::Matrix3d no_height
        = kNoHeightSigma * kNoHeightSigma * n * n.transpose();
    for (GnssSample& s : out.gnss)
      s.fix.covariance += no_height;
  }
  const ImuModel imu(config.imu, config.seed);
  const std::vector<double> stamps
      = config.imu.rate_hz > 0.0 ? imu.stamps(t0, t1) : scan_stamps;
  out.imu = imu.simulate(stamps, [&](double t) {
    return Eigen::Matrix3d(interpolatePose(T_map_scan, t).linear() * R_scan_imu);
  });
  return out;
}

} // namespace sim
} // namespace pcl_penalty_icp
