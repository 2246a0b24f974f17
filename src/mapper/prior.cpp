#include <pcl_penalty_icp/mapper/prior.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

bool
usable(const io::GnssFix& fix)
{
  return fix.status != io::GnssStatus::NoFix && fix.position_enu.allFinite()
         && fix.covariance.allFinite() && fix.covariance.diagonal().minCoeff() > 0.0;
}

/// Rotation of T scaled to a fraction r of its angle.
Eigen::Matrix3d
scaleRotation(const Eigen::Matrix3d& R, double r)
{
  const Eigen::AngleAxisd aa(R);
  return Eigen::AngleAxisd(aa.angle() * r, aa.axis()).toRotationMatrix();
}

PoseFilterNoise
filterNoise(const PriorConfig& c, MapperMode mode)
{
  PoseFilterNoise n;
  n.accel_sigma = c.accel_sigma;
  n.accel_sigma_bound = c.accel_sigma;
  n.initial_velocity_sigma = c.initial_velocity_sigma;
  // Without registrations nothing tells the map's offset from the position.
  n.map_drift_sigma = modeRow(mode).map_offset_state ? c.map_drift_sigma : 0.0;
  return n;
}

} // namespace

Prior::Prior(const PriorConfig& config,
             const GateConfig& gate,
             const PenaltiesConfig& penalties,
             MapperMode mode,
             const io::Extrinsics& extrinsics)
: config_(config)
, penalties_(penalties)
, row_(modeRow(mode))
, extrinsics_(extrinsics)
, R_imu_scan_(
      Eigen::Quaterniond(extrinsics.T_scan_imu.linear()).conjugate().normalized())
, heading_(config)
, filter_(filterNoise(config, mode))
, predicted_(filter_)
, gate_(gate.sigmas, gate.evidence)
, accel_(config.accel_sigma_min, config.accel_sigma)
{}

Eigen::Quaterniond
Prior::mapScanFromImu(const Eigen::Quaterniond& R_world_imu) const
{
  const Eigen::Quaterniond R_map_world(
      Eigen::AngleAxisd(-heading_.offset(), Eigen::Vector3d::UnitZ()));
  return (R_map_world * R_world_imu * R_imu_scan_).normalized();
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
  const double dt = frames_ > 0 ? frame.stamp - last_stamp_ : 0.0;

  // Attitude: the IMU's change on the last (registered) attitude, else the last
  // angular velocity. Its sigma grows with the time since the last pose.
  Eigen::Matrix3d R = last_pose_.linear();
  est.rotation_source = "none";
  est.rotation_sigma = M_PI; // nothing known: the gate does not judge the rotation
  if (est.R_map_scan_imu && (!row_.registration || frames_ == 0 || !last_imu_)) {
    R = est.R_map_scan_imu->toRotationMatrix();
    est.rotation_source = "imu";
    est.rotation_sigma = std::max(frame.imu->rpy_stddev.maxCoeff(),
                                  penalties_.attitude.heading_stddev);
  } else if (est.R_map_scan_imu) {
    const Eigen::Quaterniond prev = mapScanFromImu(*last_imu_);
    R = (*est.R_map_scan_imu * prev.conjugate()).toRotationMatrix() * R;
    est.rotation_source = "imu-increment";
    est.rotation_sigma = config_.imu_rotation_rate_sigma * dt;
  } else if (frames_ > 1 && last_dt_ > 0.0 && dt > 0.0) {
    R = R * scaleRotation(last_delta_.linear(), std::min(dt / last_dt_, 5.0));
    est.rotation_source = "constant-velocity";
    est.rotation_sigma = config_.angular_accel_sigma * dt * dt;
  }

  // Position: the filter's prediction (F1, F2), then the fix through the gate (F3).
  // Registering modes predict with the acceleration noise their registrations show
  // (F6); prior mode with the configured bound.
  if (row_.registration)
    filter_.setAccelSigma(accel_.sigma());
  predict_dt_ = dt;
  if (filter_.initialised())
    filter_.predict(dt,
                    frames_ > 0 ? Eigen::Matrix3d(R * last_pose_.linear().transpose())
                                : Eigen::Matrix3d::Identity(),
                    headingSigma());
  predicted_ = filter_;
  est.velocity_known = predicted_.velocityKnown();
  est.translation_source = filter_.initialised() ? "filter" : "none";
  const Eigen::Vector3d lever = R * extrinsics_.gnss_lever_arm_scan;
  // The first fix places the map frame in every mode; later ones are measurements
  // where the mode's row uses them, and otherwise (baseline) only move the ICP's start
  // when inside the gate.
  if (frame.gnss && usable(*frame.gnss)) {
    io::GnssFix f = *frame.gnss;
    f.covariance *= penalties_.gnss_covariance_scale;
    if (!filter_.initialised()) {
      // The first fix starts the filter (and defines the map frame's offset).
      filter_.initialise(f.position_enu - lever, f.covariance);
      est.gnss = f;
      est.translation_source = "gnss";
    } else {
      const Innovation in = filter_.gnssInnovation(f.position_enu, f.covariance, lever);
      est.gnss_mahalanobis_squared = in.mahalanobis_squared;
      if (!row_.gnss_filter) {
        if (gate_.inside(in.mahalanobis_squared)) {
          filter_.updateGnss(f.position_enu, f.covariance, lever); // undone in update()
          est.translation_source = "gnss-start";
        }
        est.T_map_scan.linear() = R;
        est.T_map_scan.translation() = filter_.position();
        est.position_covariance = filter_.positionCovariance();
        est.predicted_position = predicted_.position();
        est.predicted_position_covariance = predicted_.positionCovariance();
        return est;
      }
      const GateDecision d = gate_.test(in);
      if (d == GateDecision::Rejected)
        est.gnss_rejected = true;
      else {
        est.gnss = f;
        est.gnss_reacquired = d == GateDecision::AcceptedOnEvidence;
        // The ICP starts from the filter updated with the fix. With registrations
        // that update is tentative: update() redoes it after the registration's, from
        // the prediction kept here, so that the registration pins the position first
        // and the fix's disagreement with the map goes to the map's offset b (not to
        // the velocity).
        if (est.gnss_reacquired)
          filter_.acceptJump(in.nu);
        filter_.updateGnss(f.position_enu, f.covariance, lever);
        est.translation_source = "gnss";
      }
    }
  }
  if (!filter_.initialised()) // no fix yet: the map frame starts at the first scan
    filter_.initialise(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero());
  est.T_map_scan.linear() = R;
  est.T_map_scan.translation() = filter_.position();
  est.position_covariance = filter_.positionCovariance();
  est.predicted_position
      = predicted_.initialised() ? predicted_.position() : filter_.position();
  est.predicted_position_covariance = predicted_.initialised()
                                          ? predicted_.positionCovariance()
                                          : filter_.positionCovariance();
  return est;
}

double
Prior::headingSigma() const
{
  // A map built with an IMU heading whose magnetic offset is not known yet is rotated
  // from the GNSS frame by up to that offset (30 deg as 1 sigma); a true heading or an
  // estimated one, by its sigma.
  return heading_.known() ? std::sqrt(heading_.variance()) : 0.5;
}

void
Prior::reapplyFix(PriorEstimate& prior)
{
  if (!row_.registration || frames_ == 0 || !prior.gnss)
    return;
  filter_ = predicted_;
  const Eigen::Vector3d lever
      = prior.T_map_scan.linear() * extrinsics_.gnss_lever_arm_scan;
  if (prior.gnss_reacquired)
    filter_.acceptJump(
        filter_.gnssInnovation(prior.gnss->position_enu, prior.gnss->covariance, lever)
            .nu);
  filter_.updateGnss(prior.gnss->position_enu, prior.gnss->covariance, lever);
  prior.T_map_scan.translation() = filter_.position();
  prior.position_covariance = filter_.positionCovariance();
}

bool
Prior::acceptsRegistration(const PriorEstimate& prior,
                           const Eigen::Isometry3d& T,
                           const Eigen::Matrix3d& C_rotation,
                           const Eigen::Matrix3d& C_position,
                           std::string* why) const
{
  // Against the prediction before the fix (in registering modes the fix's update was
  // tentative): a registration that keeps to the map while the fix disagrees with it
  // is what b is for, not an outlier.
  const PoseFilter& reference = row_.registration ? predicted_ : filter_;
  // Against the prediction as wide as the platform's configured acceleration allows
  // (P_bound: F2 with prior.accel_sigma, not the learnt F6 value): a registration is a
  // precise measurement of the platform's own motion, refused only when no manoeuvre
  // explains it.
  const Innovation pos
      = reference.registrationGateInnovation(T.translation(), C_position);
  const Eigen::AngleAxisd aa(T.linear() * prior.T_map_scan.linear().transpose());
  const Eigen::Vector3d r = aa.angle() * aa.axis();
  const double s2 = prior.rotation_sigma * prior.rotation_sigma;
  const Eigen::Matrix3d S_rot = s2 * Eigen::Matrix3d::Identity() + C_rotation;
  const Eigen::LLT<Eigen::Matrix3d> llt(S_rot);
  const double d2_rot = llt.info() == Eigen::Success && r.allFinite()
                            ? r.dot(llt.solve(r))
                            : std::numeric_limits<double>::infinity();
  const bool ok = gate_.inside(pos.mahalanobis_squared) && gate_.inside(d2_rot);
  if (!ok && why) {
    std::ostringstream os;
    os.precision(3);
    os << "outside the gate (position " << pos.nu.norm() << " m, "
       << std::sqrt(pos.mahalanobis_squared) << " sigma; rotation "
       << aa.angle() * 180.0 / M_PI << " deg, " << std::sqrt(d2_rot) << " sigma)";
    *why = os.str();
  }
  return ok;
}

void
Prior::learnMotionNoise(const Eigen::Isometry3d& T, const Eigen::Matrix3d& C_position)
{
  // Against the prediction before the fix, as the gate judges it; not while the
  // velocity is unknown (the prediction's error is then the velocity's, not an
  // acceleration), nor while the platform stands (prior.moving_speed): standing says
  // nothing of how it accelerates when it drives off.
  if (!row_.registration || frames_ == 0 || !predicted_.initialised()
      || !predicted_.velocityKnown())
    return;
  const double dt = predict_dt_;
  const double speed
      = dt > 0.0 ? (T.translation() - last_pose_.translation()).norm() / dt : 0.0;
  if (!(predicted_.velocity().norm() >= config_.moving_speed)
      || !(speed >= config_.moving_speed))
    return;
  accel_.add(predicted_.registrationInnovation(T.translation(), C_position),
             C_position,
             predict_dt_,
             predicted_.accelSigma());
}

void
Prior::shiftFixes(const Eigen::Vector3d& delta)
{
  filter_.shiftMapFrame(delta);
  predicted_.shiftMapFrame(delta);
}

void
Prior::update(const io::Frame& frame,
              const PriorEstimate& prior,
              const Eigen::Isometry3d& T,
              const std::optional<Eigen::Matrix3d>& registration)
{
  if (row_.registration && frames_ > 0)
    filter_
        = predicted_; // the fix's update in predict() was tentative (or the start's)
  if (registration && !filter_.updateRegistration(T.translation(), *registration))
    filter_.setPosition(T.translation()); // no usable covariance: take the pose
  if (row_.registration && prior.gnss && frames_ > 0) {
    // The fix the gate let through (given in the map frame as it is now: the map
    // anchor may have moved it since predict()).
    const Eigen::Vector3d lever = T.linear() * extrinsics_.gnss_lever_arm_scan;
    if (prior.gnss_reacquired)
      filter_.acceptJump(
          filter_
              .gnssInnovation(prior.gnss->position_enu, prior.gnss->covariance, lever)
              .nu);
    filter_.updateGnss(prior.gnss->position_enu, prior.gnss->covariance, lever);
  }
  if (frames_ > 0) {
    const double dt = frame.stamp - last_stamp_;
    if (dt > 0.0) {
      last_delta_ = last_pose_.inverse() * T;
      last_dt_ = dt;
    }
  }
  // A jump of the prior-mode pose to a fix accepted on evidence is not a velocity.
  if (prior.gnss_reacquired && !row_.registration)
    last_delta_ = Eigen::Isometry3d::Identity();
  last_pose_ = T;
  last_stamp_ = frame.stamp;
  if (frame.imu && prior.R_map_scan_imu)
    last_imu_ = frame.imu->orientation.normalized();
  else
    last_imu_.reset();
  ++frames_;
}

} // namespace mapper
} // namespace pcl_penalty_icp
