#include <pcl_penalty_icp/mapper/sanity_checks.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

bool
isUnitQuaternion(const Eigen::Quaterniond& q, double tolerance)
{
  const double n = q.norm();
  return std::isfinite(n) && std::abs(n - 1.0) <= tolerance;
}

/// [a0, a1] and [b0, b1] share no instant.
bool
disjoint(double a0, double a1, double b0, double b1)
{
  return a1 < b0 || b1 < a0;
}

} // namespace

void
SanityChecks::Tally::add(std::size_t index, double value)
{
  if (count++ == 0)
    first = index;
  worst = std::max(worst, value);
}

bool
SanityChecks::isRotation(const Eigen::Matrix3d& R, double tolerance)
{
  return R.allFinite()
         && (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff()
                <= tolerance
         && R.determinant() > 0.0;
}

SanityChecks::SanityChecks(const io::Extrinsics& extrinsics, SanityLimits limits)
: limits_(limits)
{
  if (!isRotation(extrinsics.T_scan_imu.linear(), limits_.rotation_tolerance)) {
    std::ostringstream os;
    os << "the extrinsics' rotation T_scan_imu is not a rotation (R^T R != I or det "
          "<= 0; det "
       << extrinsics.T_scan_imu.linear().determinant()
       << "): the IMU attitude reaches the scan frame distorted";
    early_.push_back(os.str());
  }
}

void
SanityChecks::observe(const io::Frame& frame)
{
  if (frames_++ == 0)
    first_stamp_ = last_stamp_ = frame.stamp;
  first_stamp_ = std::min(first_stamp_, frame.stamp);
  last_stamp_ = std::max(last_stamp_, frame.stamp);
  if (frame.scan && !frame.scan->empty()) {
    std::size_t nonfinite = 0;
    double far = 0.0;
    for (const auto& p : frame.scan->points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        ++nonfinite;
        continue;
      }
      far = std::max(far, double(p.getVector3fMap().norm()));
    }
    const double fraction = double(nonfinite) / double(frame.scan->size());
    if (fraction > limits_.max_nonfinite_fraction)
      nonfinite_.add(frame.index, fraction);
    if (far > limits_.max_plausible_range)
      far_.add(frame.index, far);
  }
  if (frame.imu
      && !isUnitQuaternion(frame.imu->orientation, limits_.rotation_tolerance))
    imu_rotation_.add(frame.index, std::abs(frame.imu->orientation.norm() - 1.0));
}

std::vector<std::string>
SanityChecks::finish(const std::vector<io::GnssFix>& gnss,
                     const std::vector<io::ImuSample>& imu,
                     const std::vector<io::StampedPose>& trajectory) const
{
  std::vector<std::string> out = early_;
  auto line = [&](const auto&... parts) {
    std::ostringstream os;
    os.precision(6);
    (os << ... << parts);
    out.push_back(os.str());
  };
  if (nonfinite_.count)
    line(nonfinite_.count,
         " scan(s) have over ",
         100.0 * limits_.max_nonfinite_fraction,
         "% non-finite points (first: scan ",
         nonfinite_.first,
         ", worst ",
         100.0 * nonfinite_.worst,
         "%)");
  if (far_.count)
    line(far_.count,
         " scan(s) hold points beyond ",
         limits_.max_plausible_range,
         " m of the sensor (first: scan ",
         far_.first,
         ", farthest ",
         far_.worst,
         " m): corrupt values, not returns");
  if (imu_rotation_.count)
    line(imu_rotation_.count,
         " scan(s) have an IMU orientation that is not a rotation "
         "(|q| != 1; first: scan ",
         imu_rotation_.first,
         ")");
  std::size_t bad_q = 0;
  for (const io::ImuSample& s : imu)
    bad_q += !isUnitQuaternion(s.orientation, limits_.rotation_tolerance);
  if (bad_q)
    line(bad_q,
         " of ",
         imu.size(),
         " IMU samples have an orientation that is not a rotation (|q| != 1)");

  if (frames_ > 0 && !gnss.empty()
      && disjoint(gnss.front().stamp, gnss.back().stamp, first_stamp_, last_stamp_))
    line("the GNSS clock [",
         std::to_string(gnss.front().stamp),
         ", ",
         std::to_string(gnss.back().stamp),
         "] s does not overlap the scans' [",
         std::to_string(first_stamp_),
         ", ",
         std::to_string(last_stamp_),
         "] s: the streams are on different clocks");
  if (frames_ > 0 && !imu.empty()
      && disjoint(imu.front().stamp, imu.back().stamp, first_stamp_, last_stamp_))
    line("the IMU clock [",
         std::to_string(imu.front().stamp),
         ", ",
         std::to_string(imu.back().stamp),
         "] s does not overlap the scans' [",
         std::to_string(first_stamp_),
         ", ",
         std::to_string(last_stamp_),
         "] s");

  // Fixes that stay within their sigmas while the registered trajectory travels.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double sigma = 0.0;
  std::size_t n = 0;
  for (const io::GnssFix& f : gnss) {
    if (f.status == io::GnssStatus::NoFix || !f.position_enu.allFinite())
      continue;
    mean += f.position_enu;
    sigma = std::max(sigma, std::sqrt(std::max(0.0, f.covariance.trace())));
    ++n;
  }
  if (n >= 2 && trajectory.size() >= 2) {
    mean /= double(n);
    double spread = 0.0;
    for (const io::GnssFix& f : gnss)
      if (f.status != io::GnssStatus::NoFix && f.position_enu.allFinite())
        spread = std::max(spread, (f.position_enu - mean).norm());
    double travel = 0.0;
    const Eigen::Vector3d start = trajectory.front().pose.translation();
    for (const io::StampedPose& p : trajectory)
      if (p.pose.translation().allFinite())
        travel = std::max(travel, (p.pose.translation() - start).norm());
    if (travel > limits_.moving_distance && spread <= std::max(3.0 * sigma, 0.5))
      line("the GNSS fixes stay within ",
           spread,
           " m (3 sigma ",
           3.0 * sigma,
           " m) while the registered trajectory moves ",
           travel,
           " m: frozen or repeated fixes pull the map back");
  }
  return out;
}

} // namespace mapper
} // namespace pcl_penalty_icp
