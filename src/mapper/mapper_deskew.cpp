// Mapper::deskewed: the motion compensation step of Mapper::process (deskew.h), kept
// apart from the predict -> register -> update loop of mapper.cpp.
#include <pcl_penalty_icp/mapper/deskew.h>
#include <pcl_penalty_icp/mapper/mapper.h>

#include <algorithm>

namespace pcl_penalty_icp {
namespace mapper {

pcl::PointCloud<pcl::PointXYZI>::ConstPtr
Mapper::deskewed(const io::Frame& frame, ScanReport& report) const
{
  if (!config_.scan.deskew) {
    report.deskew = "off";
    return frame.scan;
  }
  std::string times_source;
  const std::vector<float> times
      = framePointTimes(frame, times_source, config_.parallelism);
  if (times.empty()) {
    report.deskew = times_source.empty() ? "none (no point times, no sweep timing)"
                                         : times_source;
    return frame.scan;
  }
  // D1's twist: the constant velocity of the last registrations ...
  SweepMotion motion;
  Eigen::Isometry3d delta;
  double dt = 0.0;
  if (prior_.lastMotion(delta, dt))
    motion = constantVelocityMotion(delta, dt);
  // ... and the rotation of the IMU over the sweep (D4's cubic through its samples,
  // or its mean rate for a slow IMU), the window widened by half the sweep's span on
  // either side so that the fit averages more samples.
  if (config_.scan.deskew_use_imu && !frame.imu_window.empty()) {
    const auto [lo, hi] = std::minmax_element(times.begin(), times.end());
    const double span = std::max(0.0, double(*hi) - double(*lo));
    const double t0 = *lo - 0.5 * span, t1 = *hi + 0.5 * span;
    const Eigen::Matrix3d& R_si = extrinsics_.T_scan_imu.linear();
    if (auto fit = imuRotationFit(frame.imu_window, frame.stamp, t0, t1, R_si)) {
      motion.angular_velocity = fit->rate(0.5 * (*lo + *hi));
      motion.imu_rotation = fit;
      motion.rotation_source = "imu";
    } else if (const auto w = imuAngularVelocity(
                   frame.imu_window, frame.stamp + t0, frame.stamp + t1, R_si)) {
      motion.angular_velocity = *w;
      motion.rotation_source = "imu-rate";
    }
  }
  if (motion.rotation_source.empty() && motion.translation_source.empty()) {
    report.deskew = "none (no motion yet)";
    return frame.scan;
  }
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZI>>(*frame.scan);
  deskewScan(*out, times, motion, config_.parallelism);
  report.deskew
      = times_source + ", rotation "
        + (motion.rotation_source.empty() ? "none" : motion.rotation_source)
        + ", translation "
        + (motion.translation_source.empty() ? "none" : motion.translation_source);
  return out;
}

} // namespace mapper
} // namespace pcl_penalty_icp
