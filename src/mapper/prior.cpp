#include <pcl_penalty_icp/mapper/prior.h>

#include <Eigen/Cholesky>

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

/// T scaled to a fraction r of itself (translation and rotation angle).
Eigen::Isometry3d
scaleMotion(const Eigen::Isometry3d& T, double r)
{
  Eigen::AngleAxisd aa(T.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(aa.angle() * r, aa.axis()).toRotationMatrix();
  out.translation() = T.translation() * r;
  return out;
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
  if (!known_) {
    sum_sin_ += dist * std::sin(obs);
    sum_cos_ += dist * std::cos(obs);
    distance_used_ += dist;
    if (distance_used_ >= config_.heading_estimation_distance) {
      offset_ = std::atan2(sum_sin_, sum_cos_);
      known_ = true;
    }
    return true;
  }
  distance_used_ += dist;
  offset_
      = wrapAngle(offset_ + config_.heading_correction_gain * wrapAngle(obs - offset_));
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

Prior::Prior(const PriorConfig& config,
             const GateConfig& gate,
             const PenaltiesConfig& penalties,
             MapperMode mode,
             const io::Extrinsics& extrinsics)
: config_(config)
, gate_(gate)
, gnss_covariance_scale_(penalties.gnss_covariance_scale)
, mode_(mode)
, extrinsics_(extrinsics)
, R_imu_scan_(
      Eigen::Quaterniond(extrinsics.T_scan_imu.linear()).conjugate().normalized())
, heading_(config)
{}

Eigen::Quaterniond
Prior::mapScanFromImu(const Eigen::Quaterniond& R_world_imu) const
{
  const Eigen::Quaterniond R_map_world(
      Eigen::AngleAxisd(-heading_.offset(), Eigen::Vector3d::UnitZ()));
  return (R_map_world * R_world_imu * R_imu_scan_).normalized();
}

bool
Prior::goodForIncrement(const io::GnssFix& fix) const
{
  return horizontalSigma(fix) <= config_.gnss_max_sigma;
}

bool
Prior::incrementAgreesWithMotion(const Eigen::Vector3d& t_cv,
                                 const Eigen::Vector3d& t_gnss,
                                 const Eigen::Matrix3d& C_increment,
                                 double dt) const
{
  // The innovation of the GNSS increment against the constant-velocity prediction,
  // in the metric of S = C_cv + C_increment with C_cv = (a dt^2 / 2)^2 I for an
  // unpredicted acceleration a (1-sigma per axis). Beyond gate.sigmas it is a
  // jump the platform cannot have made.
  const double s_cv = 0.5 * config_.accel_sigma * dt * dt;
  const Eigen::Matrix3d S = s_cv * s_cv * Eigen::Matrix3d::Identity() + C_increment;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive())
    return true; // no usable uncertainty: nothing to gate on
  const Eigen::Vector3d innovation = t_gnss - t_cv;
  const double d2 = innovation.dot(ldlt.solve(innovation));
  return d2 <= gate_.sigmas * gate_.sigmas;
}

PriorEstimate
Prior::predict(const io::Frame& frame)
{
  PriorEstimate est;
  const bool have_imu = frame.imu && frame.imu->orientation.coeffs().allFinite()
                        && std::abs(frame.imu->orientation.norm() - 1.0) < 1e-2;
  if (frame.gnss && have_imu)
    heading_.add(*frame.gnss, frame.imu->orientation.normalized());
  if (have_imu)
    est.R_map_scan_imu = mapScanFromImu(frame.imu->orientation.normalized());

  // Constant-velocity prediction (also the gate of the GNSS fix).
  Eigen::Isometry3d cv = last_pose_;
  const double dt = frames_ > 0 ? frame.stamp - last_stamp_ : 0.0;
  const bool have_cv = frames_ > 1 && last_dt_ > 0.0 && dt > 0.0;
  if (have_cv)
    cv = last_pose_ * scaleMotion(last_delta_, std::min(dt / last_dt_, 5.0));

  // Rotation.
  Eigen::Matrix3d R = cv.linear();
  est.rotation_source = frames_ > 1 ? "constant-velocity" : "none";
  if (est.R_map_scan_imu) {
    if (mode_ == MapperMode::Prior || frames_ == 0 || !last_imu_) {
      R = est.R_map_scan_imu->toRotationMatrix();
      est.rotation_source = "imu";
    } else {
      const Eigen::Quaterniond prev = mapScanFromImu(*last_imu_);
      R = (*est.R_map_scan_imu * prev.conjugate()).toRotationMatrix()
          * last_pose_.linear();
      est.rotation_source = "imu-increment";
    }
  }

  // The fix: usable and consistent with the constant-velocity prediction.
  std::optional<io::GnssFix> fix;
  if (frame.gnss && usable(*frame.gnss)) {
    io::GnssFix f = *frame.gnss;
    f.covariance *= gnss_covariance_scale_;
    Eigen::Vector3d predicted = cv * extrinsics_.gnss_lever_arm_scan;
    // Without penalties the map is not tied to ENU and drifts from the fixes by
    // design: gate the fix on its motion since the last accepted fix instead.
    if (mode_ == MapperMode::Baseline && last_fix_)
      predicted = last_fix_->position_enu
                  + (cv * extrinsics_.gnss_lever_arm_scan
                     - last_fix_pose_ * extrinsics_.gnss_lever_arm_scan);
    const double sigma = std::sqrt(f.covariance.trace());
    const double age = std::max(0.0, frame.stamp - last_accepted_fix_stamp_);
    // The prediction is only as good as the fix it last followed: after a stretch of
    // Single fixes (sigma ~3 m) an RTK fix metres away is the truth coming back, not an
    // outlier.
    const double combined = std::hypot(sigma, last_accepted_sigma_);
    const double gate = gate_.sigmas * combined + 1.0 + 0.5 * std::min(age, 60.0);
    const bool inside = (f.position_enu - predicted).norm() <= gate;
    if (frames_ == 0 || inside || rejected_in_row_ + 1 >= gate_.max_rejections) {
      fix = f;
      est.gnss = f;
      est.gnss_reacquired = frames_ > 0 && !inside;
      rejected_in_row_ = 0;
      last_accepted_sigma_ = sigma;
    } else {
      est.gnss_rejected = true;
      ++rejected_in_row_;
    }
  }

  // Translation.
  const Eigen::Vector3d lever = extrinsics_.gnss_lever_arm_scan;
  Eigen::Vector3d t = cv.translation();
  est.translation_source = frames_ > 1 ? "constant-velocity" : "none";
  if (fix && (mode_ == MapperMode::Prior || frames_ == 0)) {
    t = fix->position_enu - R * lever;
    est.translation_source = "gnss";
  } else if (fix && anchor_fix_ && goodForIncrement(*fix)
             && fix->stamp - anchor_fix_->stamp <= 1.0 + 1e-9) {
    const Eigen::Matrix3d R_anchor = anchor_pose_.linear();
    const Eigen::Vector3d t_gnss = anchor_pose_.translation()
                                   + (fix->position_enu - R * lever)
                                   - (anchor_fix_->position_enu - R_anchor * lever);
    // The receiver's errors are time-correlated (first-order Gauss-Markov, time
    // constant tau): the increment over dt has covariance (1 - e^(-dt/tau)) (C + C').
    const double dt_fix = std::max(0.0, fix->stamp - anchor_fix_->stamp);
    const double decorrelated
        = 1.0 - std::exp(-dt_fix / config_.gnss_error_correlation_s);
    if (!have_cv
        || incrementAgreesWithMotion(t,
                                     t_gnss,
                                     decorrelated
                                         * (fix->covariance + anchor_fix_->covariance),
                                     dt)) {
      t = t_gnss;
      est.translation_source = "gnss-increment";
    } else
      est.gnss_increment_rejected = true; // constant velocity
  }
  est.T_map_scan.linear() = R;
  est.T_map_scan.translation() = t;
  return est;
}

void
Prior::shiftFixes(const Eigen::Vector3d& delta)
{
  if (anchor_fix_)
    anchor_fix_->position_enu -= delta;
  if (last_fix_)
    last_fix_->position_enu -= delta;
}

void
Prior::update(const io::Frame& frame,
              const PriorEstimate& prior,
              const Eigen::Isometry3d& T)
{
  if (frames_ > 0) {
    const double dt = frame.stamp - last_stamp_;
    if (dt > 0.0) {
      last_delta_ = last_pose_.inverse() * T;
      last_dt_ = dt;
    }
  }
  // The jump to the fix is not a velocity (a baseline pose never jumps to the fix).
  if (prior.gnss_reacquired && mode_ != MapperMode::Baseline)
    last_delta_ = Eigen::Isometry3d::Identity();
  last_pose_ = T;
  last_stamp_ = frame.stamp;
  if (frame.imu && prior.R_map_scan_imu)
    last_imu_ = frame.imu->orientation.normalized();
  else
    last_imu_.reset();
  if (prior.gnss) {
    last_accepted_fix_stamp_ = frame.stamp;
    last_fix_ = prior.gnss;
    last_fix_pose_ = T;
    if (goodForIncrement(*prior.gnss) && !prior.gnss_increment_rejected) {
      anchor_fix_ = prior.gnss;
      anchor_pose_ = T;
    }
  }
  ++frames_;
}

} // namespace mapper
} // namespace pcl_penalty_icp
