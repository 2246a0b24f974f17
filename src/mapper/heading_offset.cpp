#include <pcl_penalty_icp/mapper/heading_offset.h>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

double
horizontalSigma(const io::GnssFix& fix)
{
  return std::sqrt(std::max(0.0, 0.5 * (fix.covariance(0, 0) + fix.covariance(1, 1))));
}

bool
usable(const io::GnssFix& fix)
{
  return fix.status != io::GnssStatus::NoFix && fix.position_enu.allFinite()
         && fix.covariance.allFinite() && fix.covariance.diagonal().minCoeff() > 0.0;
}

Eigen::Quaterniond
slerpImu(const std::vector<io::ImuSample>& imu, double t, bool& ok)
{
  ok = false;
  if (imu.empty() || t < imu.front().stamp || t > imu.back().stamp)
    return Eigen::Quaterniond::Identity();
  auto it = std::lower_bound(
      imu.begin(), imu.end(), t, [](const io::ImuSample& s, double v) {
        return s.stamp < v;
      });
  ok = true;
  if (it == imu.begin())
    return it->orientation;
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double span = b.stamp - a.stamp;
  const double u = span > 0.0 ? (t - a.stamp) / span : 0.0;
  return a.orientation.slerp(u, b.orientation);
}

} // namespace

double
wrapAngle(double a)
{
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0)
    a += 2.0 * M_PI;
  return a - M_PI;
}

double
imuYaw(const Eigen::Quaterniond& R_world_imu)
{
  const Eigen::Vector3d f = R_world_imu * Eigen::Vector3d::UnitX();
  return std::atan2(f.y(), f.x());
}

HeadingOffsetEstimator::HeadingOffsetEstimator(const PriorConfig& config)
: config_(config)
{}

void
HeadingOffsetEstimator::setOffset(double delta, bool fixed)
{
  offset_ = wrapAngle(delta);
  known_ = true;
  variance_ = fixed ? 0.0 : std::max(variance_, 0.05 * 0.05);
  fixed_ = fixed;
}

bool
HeadingOffsetEstimator::add(const io::GnssFix& fix,
                            const Eigen::Quaterniond& R_world_imu)
{
  if (fixed_ || !(fix.stamp > last_stamp_))
    return false;
  last_stamp_ = fix.stamp;
  const double sigma = horizontalSigma(fix);
  if (!usable(fix) || sigma > 0.1 || !R_world_imu.coeffs().allFinite()) {
    anchor_.reset(); // a bad fix breaks the stretch
    return false;
  }
  const double yaw = imuYaw(R_world_imu);
  if (!anchor_ || fix.stamp - anchor_->stamp > 2.0) {
    anchor_ = fix;
    anchor_yaw_ = yaw;
    return false;
  }
  const Eigen::Vector2d d = (fix.position_enu - anchor_->position_enu).head<2>();
  const double dist = d.norm();
  const double dt = fix.stamp - anchor_->stamp;
  const double need = std::max(config_.heading_track_segment,
                               20.0 * std::max(sigma, horizontalSigma(*anchor_)));
  if (dt > 0.0 && dist / dt < config_.moving_speed) {
    // Standing still or creeping: the track says nothing about the heading.
    anchor_ = fix;
    anchor_yaw_ = yaw;
    return false;
  }
  if (dist < need)
    return false;
  const double track = std::atan2(d.y(), d.x());
  // IMU yaw over the stretch: circular mean of its two ends.
  const double imu_mid = std::atan2(std::sin(yaw) + std::sin(anchor_yaw_),
                                    std::cos(yaw) + std::cos(anchor_yaw_));
  const double obs = wrapAngle(imu_mid - track);
  anchor_ = fix;
  anchor_yaw_ = yaw;
  if (known_ && std::abs(wrapAngle(obs - offset_)) > M_PI / 3.0)
    return false; // reversing, or a turn too sharp for the stretch
  ++observations_;
  // H1: the observation's variance, the track heading's (two fixes dist apart) plus
  // what the track and the IMU's x axis disagree by (side slip, vibration).
  const double s_track = std::hypot(sigma, horizontalSigma(*anchor_)) / dist;
  const double s_obs = config_.heading_observation_sigma;
  const double r = s_track * s_track + s_obs * s_obs;
  if (!known_) {
    sum_sin_ += dist * std::sin(obs);
    sum_cos_ += dist * std::cos(obs);
    sum_info_ += 1.0 / r;
    distance_used_ += dist;
    if (distance_used_ >= config_.heading_estimation_distance) {
      offset_ = std::atan2(sum_sin_, sum_cos_);
      variance_ = 1.0 / sum_info_;
      known_ = true;
    }
    return true;
  }
  // H2: the offset is a state of the prior, walking with the distance (magnetic
  // disturbances change along the way); each observation corrects it by the Kalman
  // gain K = P / (P + r).
  const double walk = config_.heading_offset_walk;
  variance_ += walk * walk * dist;
  const double K = variance_ / (variance_ + r);
  distance_used_ += dist;
  offset_ = wrapAngle(offset_ + K * wrapAngle(obs - offset_));
  variance_ *= 1.0 - K;
  return true;
}

std::optional<double>
estimateHeadingOffset(const std::vector<io::GnssFix>& gnss,
                      const std::vector<io::ImuSample>& imu,
                      const PriorConfig& config,
                      bool keep_correcting)
{
  HeadingOffsetEstimator est(config);
  for (const auto& fix : gnss) {
    bool ok = false;
    const Eigen::Quaterniond q = slerpImu(imu, fix.stamp, ok);
    if (!ok)
      continue;
    est.add(fix, q);
    if (est.known() && !keep_correcting)
      break;
  }
  if (!est.known())
    return std::nullopt;
  return est.offset();
}

} // namespace mapper
} // namespace pcl_penalty_icp
