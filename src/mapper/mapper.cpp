#include <pcl_penalty_icp/mapper/mapper.h>
#include <pcl_penalty_icp/mapper/mode_table.h>
#include <pcl_penalty_icp/mapper/scan_filter.h>

#include <pcl/common/transforms.h>
#include <pcl/console/print.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <sstream>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

double
msSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now()
                                                   - t0)
      .count();
}

MapperConfig
validated(const MapperConfig& c)
{
  c.validate();
  return c;
}

} // namespace

Mapper::Mapper(const MapperConfig& config, const io::Extrinsics& extrinsics)
: config_(validated(config))
, extrinsics_(extrinsics)
, prior_(config_.prior, config_.gate, config_.penalties, config_.mode, extrinsics)
, map_(std::make_unique<LocalMap>(config_.map, config_.parallelism))
, cut_(std::make_unique<CutMap>(config_.map, config_.map_index, config_.fallback))
, incremental_(config_.map_index.type == MapIndex::Incremental
                       && config_.mode != MapperMode::Prior
                   ? std::make_unique<IncrementalCutMap>(config_.map,
                                                         config_.map_index,
                                                         config_.icp,
                                                         config_.fallback,
                                                         config_.parallelism,
                                                         map_->gaussianParams())
                   : nullptr)
, icp_(std::make_unique<Icp>())
, anchor_(config_.mode == MapperMode::Prior ? 0.0 : config_.prior.map_anchor_distance)
, output_drift_(modeRow(config_.mode).drift_output ? config_.prior.output_drift
                                                   : OutputDrift::None)
{
  const IcpConfig& icp = config_.icp;
  icp_->setMaximumIterations(icp.max_iterations);
  icp_->setMaxCorrespondenceDistance(icp.max_correspondence_distance);
  // Convergence on what the step does to the scan's points (RMS displacement), not on
  // the increment's translation about the map's origin, which grows with the distance
  // from it: PCL's translation criterion is off (0).
  icp_->setStepMotionEpsilon(icp.translation_epsilon);
  icp_->setTransformationEpsilon(0.0);
  icp_->setTransformationRotationEpsilon(std::cos(icp.rotation_epsilon));
  icp_->setEuclideanFitnessEpsilon(-1.0);
  icp_->setCostMode(icp.cost_mode);
  icp_->setScale(icp.scale);
  icp_->setRobustKernel(icp.robust_kernel);
  icp_->setMinTargetPoints(config_.fallback.min_correspondences);
  icp_->setGaussianEstimationParams(map_->gaussianParams());
  icp_->setParallelism(config_.parallelism);
  icp_->setStopWhenObjectiveRises(icp.stop_when_objective_rises);
  icp_->setRejectBackFaces(icp.reject_back_faces);
  icp_->setWeighting(icp.weighting);
  icp_->setInformationWeighting(icp.information);
}

Penalties
Mapper::penaltiesFor(const PriorEstimate& prior) const
{
  Penalties out;
  const ModeRow& row = modeRow(config_.mode);
  // While the velocity is unknown (the second scan) the fix cannot be split into the
  // motion since the first scan and the map's offset (a first fix metres off, or a
  // platform already driving): the scan is registered on the map alone, from the
  // filter's start, and its registered antenna then tells the two apart.
  if (!prior.gnss || !row.gnss_penalty || !prior.velocity_known)
    return out;
  try {
    if (row.attitude_penalty && prior.R_map_scan_imu)
      return makeGnssAttitudePenalties(prior.gnss->position_enu,
                                       prior.gnss->covariance,
                                       extrinsics_.gnss_lever_arm_scan,
                                       *prior.R_map_scan_imu,
                                       config_.penalties.attitude);
    out.push_back(makeGnssPenalty(prior.gnss->position_enu,
                                  prior.gnss->covariance,
                                  extrinsics_.gnss_lever_arm_scan));
  } catch (const std::invalid_argument& e) {
    PCL_WARN(
        "[pcl_penalty_icp::Mapper::process] GNSS fix at %.3f gives no penalty: %s\n",
        prior.gnss->stamp,
        e.what());
    out.clear();
  }
  return out;
}

void
Mapper::moveMapFrame(const Eigen::Vector3d& o, PriorEstimate& prior)
{
  const Eigen::Vector3d delta = o - map_offset_;
  if (delta.isZero(0.0))
    return;
  map_offset_ = o;
  for (auto& p : trajectory_)
    p.pose.translation() += delta;
  if (prior.gnss)
    prior.gnss->position_enu -= delta;
  prior_.shiftFixes(delta);
}

Eigen::Isometry3d
Mapper::registerScan(const pcl::PointCloud<pcl::PointXYZ>::Ptr& scan,
                     const PriorEstimate& prior,
                     ScanReport& report)
{
  const Eigen::Vector3d sensor = prior.T_map_scan.translation();
  std::size_t cut_size = 0;
  if (incremental_) {
    // The ICP reads the cut map's cloud, search and Gaussians in place.
    report.cut_map_rebuilt = incremental_->follow(*map_, sensor) > 0;
    cut_size = incremental_->size();
    if (!target_set_ && cut_size > 0) {
      icp_->setInputTarget(incremental_->cloud());
      icp_->setTargetSearch(incremental_->search());
      icp_->setTargetGaussians(incremental_->gaussians());
      target_set_ = true;
    }
    if (!(config_.icp.scale > 0.0) && incremental_->planeVariance() > 0.0)
      icp_->setScale(1.0 / incremental_->planeVariance());
  } else {
    // Too small to register against (a scan was just inserted at the prior's pose, see
    // below): rebuilt at once instead of at the cadence.
    if (cut_->update(
            *map_, sensor, cut_->size() < config_.fallback.min_correspondences)) {
      report.cut_map_rebuilt = true;
      if (!cut_->cloud()->empty()) { // else nothing is registered (below)
        icp_->setInputTarget(cut_->cloud());
        icp_->setTargetSearch(cut_->tree()->batchTree());
      }
    }
    icp_->setTargetGaussians(cut_->gaussians());
    cut_size = cut_->size();
  }
  report.points_in_cut_map = cut_size;
  auto fail = [&](const std::string& why) {
    report.fallback = true;
    report.fallback_reason = why;
    return prior.T_map_scan;
  };
  if (cut_size < config_.fallback.min_correspondences) {
    // Nothing to register against (the map was left behind, e.g. across a lidar
    // outage longer than r_max): the scan starts the map here at the prior's pose, as
    // the first scan does. Dropping it would leave every later scan with the same
    // empty cut map, and the map would end here.
    report.starts_map = true;
    return fail("cut map has " + std::to_string(cut_size)
                + " points: the scan starts the map here, at the prior's pose");
  }

  const Penalties penalties = penaltiesFor(prior);
  report.penalties = penalties.size();
  icp_->setPenalties(penalties);
  // The scan is in its sensor's frame (the back-face test's viewpoint), whatever
  // VIEWPOINT its file carried.
  scan->sensor_origin_.setZero();
  scan->sensor_orientation_.setIdentity();
  icp_->setInputSource(scan);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  const int verbosity_was = static_cast<int>(pcl::console::getVerbosityLevel());
  pcl::console::setVerbosityLevel(
      pcl::console::L_ALWAYS); // failures are reported below
  icp_->align(aligned, prior.T_map_scan.matrix().cast<float>());
  pcl::console::setVerbosityLevel(
      static_cast<pcl::console::VERBOSITY_LEVEL>(verbosity_was));

  const auto& trace = icp_->getTrace();
  report.icp_iterations = static_cast<int>(trace.size());
  if (!trace.empty()) {
    report.correspondences = trace.back().correspondences;
    report.back_faces = trace.back().back_faces;
    const double s = icp_->getScale();
    report.scale = s;
    if (s > 0.0 && trace.back().point_cost >= 0.0)
      report.residual = std::sqrt(trace.back().point_cost / s);
  }
  const std::size_t need = std::max<std::size_t>(
      config_.fallback.min_correspondences,
      static_cast<std::size_t>(config_.fallback.min_correspondence_ratio
                               * scan->size()));
  if (report.correspondences < need) {
    std::ostringstream os;
    os << "too few correspondences (" << report.correspondences << " < " << need << ")";
    return fail(os.str());
  }
  Eigen::Isometry3d T(icp_->getFinalTransformation().cast<double>());
  if (!T.matrix().allFinite())
    return fail("ICP result not finite");
  // One gate for every mode: the registered pose against the prior's prediction,
  // each with its covariance (no separate translation and rotation thresholds).
  // Under the paper's weighting the Hessian is normalised (the scan counts as one
  // observation): its inverse is wide, so the gate is lenient there.
  C_rotation_ = icp_->getPoseCovariance().topLeftCorner<3, 3>();
  C_position_ = icp_->getPositionCovariance();
  // The Hessian sees only the noise of independent returns; the error of a real
  // registration is dominated by what it does not see (residual motion distortion,
  // the map's own blur, the voxel grid), hence a floor.
  const double sr = config_.prior.registration_sigma;
  const double sa = config_.prior.registration_rotation_sigma;
  C_position_ += sr * sr * Eigen::Matrix3d::Identity();
  C_rotation_ += sa * sa * Eigen::Matrix3d::Identity();
  std::string why;
  if (!prior_.acceptsRegistration(prior, T, C_rotation_, C_position_, &why))
    return fail("registration " + why);
  prior_.learnMotionNoise(T, C_position_);
  // Not converged within the iteration budget is accepted when the last step is small.
  if (!icp_->hasConverged() && !trace.empty()
      && (trace.back().step_motion > 10.0 * config_.icp.translation_epsilon
          || trace.back().step_rotation > 10.0 * config_.icp.rotation_epsilon))
    return fail("ICP did not converge");
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return T;
}

ScanReport
Mapper::process(const io::Frame& frame)
{
  ScanReport report;
  report.index = frame.index;
  report.stamp = frame.stamp;
  if (!std::isfinite(frame.stamp) || (have_stamp_ && !(frame.stamp > last_stamp_))) {
    report.skipped = true;
    report.fallback_reason = "stamp " + std::to_string(frame.stamp)
                             + " is not after the previous scan's; frame skipped";
    PCL_WARN("[pcl_penalty_icp::Mapper::process] frame %zu: %s\n",
             frame.index,
             report.fallback_reason.c_str());
    ++skipped_;
    report.map_size = map_->size();
    reports_.push_back(report);
    return report;
  }

  // 1. predict
  const std::clock_t cpu0 = std::clock();
  auto t0 = std::chrono::steady_clock::now();
  const FilteredScan scan
      = filterScan(deskewed(frame, report), config_.scan, config_.icp);
  last_scan_ = scan.full;
  report.points_in_scan = scan.voxel->size();
  // The fix in the map frame (ENU minus the map's offset).
  io::Frame frame_map = frame;
  if (frame_map.gnss)
    frame_map.gnss->position_enu -= map_offset_;
  PriorEstimate prior = prior_.predict(frame_map);
  // While the map is young, the fix first moves the map's offset (antenna from the
  // prior) so that its penalty agrees with the map instead of pulling the scan off it.
  const bool anchoring = prior.gnss && anchor_.active();
  const Eigen::Vector3d offset_before = map_offset_;
  Eigen::Vector3d fix_enu = Eigen::Vector3d::Zero();
  if (anchoring) {
    fix_enu = prior.gnss->position_enu + map_offset_;
    // The antenna where the map expects it: the prediction before the fix.
    const Eigen::Vector3d antenna
        = prior.predicted_position
          + prior.T_map_scan.linear() * extrinsics_.gnss_lever_arm_scan;
    // Weighted by the fix's and the prediction's covariance: while the velocity is
    // unknown (the second scan) the map does not know where to expect the antenna.
    moveMapFrame(anchor_.estimateWith(fix_enu,
                                      prior.gnss->covariance
                                          + prior.predicted_position_covariance,
                                      antenna),
                 prior);
    prior_.reapplyFix(prior); // the fix moved with the map frame
  }
  report.translation_source = prior.translation_source;
  report.accel_sigma = prior_.accelSigma();
  report.rotation_source = prior.rotation_source;
  report.time_predict_ms = msSince(t0);

  // 2. register
  t0 = std::chrono::steady_clock::now();
  Eigen::Isometry3d T = prior.T_map_scan;
  bool insert = true;
  if (scan.voxel->size() < config_.scan.min_scan_points) {
    report.fallback = true;
    report.fallback_reason = "scan has " + std::to_string(scan.voxel->size())
                             + " usable points (" + std::to_string(scan.raw_points)
                             + " raw, " + std::to_string(scan.non_finite)
                             + " non-finite)";
    insert = false;
  } else if (config_.mode != MapperMode::Prior && map_->size() > 0) {
    T = registerScan(scan.voxel, prior, report);
    insert = !report.fallback || report.starts_map;
  }
  report.time_register_ms = msSince(t0);
  if (report.fallback) {
    ++fallbacks_;
    PCL_DEBUG(
        "[pcl_penalty_icp::Mapper::process] scan %zu falls back to the prior: %s\n",
        frame.index,
        report.fallback_reason.c_str());
  }

  // 3. update (the registered antenna replaces the prior's in the map's offset)
  t0 = std::chrono::steady_clock::now();
  std::optional<Eigen::Matrix3d> registered;
  if (config_.mode != MapperMode::Prior && map_->size() > 0 && !report.fallback
      && report.icp_iterations > 0)
    registered = C_position_;
  if (anchoring) {
    if (!report.fallback)
      anchor_.add(fix_enu,
                  prior.gnss->covariance + registered.value_or(Eigen::Matrix3d::Zero()),
                  T * extrinsics_.gnss_lever_arm_scan);
    moveMapFrame(anchor_.estimate(offset_before), prior);
  }
  prior_.update(frame_map, prior, T, registered);
  if (output_drift_ == OutputDrift::Rigid) {
    if (trajectory_.empty()) {
      // The map frame's heading is the first scan's IMU yaw (its reported sigma) turned
      // by the heading offset (its sigma); without an IMU it is unknown.
      const bool yaw_known = prior.R_map_scan_imu && frame.imu
                             && std::isfinite(frame.imu->rpy_stddev.z())
                             && frame.imu->rpy_stddev.z() >= 0.0;
      alignment_yaw_sigma_
          = yaw_known ? std::hypot(frame.imu->rpy_stddev.z(), prior_.headingSigma())
                      : std::numeric_limits<double>::infinity();
    }
    if (prior.gnss && registered && frame.gnss)
      alignment_pairs_.push_back({T * extrinsics_.gnss_lever_arm_scan,
                                  frame.gnss->position_enu,
                                  prior.gnss->covariance + *registered});
  } else if (output_drift_ != OutputDrift::None) {
    // o + b after this scan's measurements (invariant under moveMapFrame: o += delta,
    // b -= delta), b's covariance then and after the prediction (drift_smoother.h).
    const PoseFilter& f = prior_.filter();
    drift_.push_back({map_offset_ + f.mapOffset(),
                      f.covariance().block<3, 3>(6, 6),
                      prior_.predictedFilter().covariance().block<3, 3>(6, 6)});
    first_point_.push_back(map_->size());
  }
  if (!trajectory_.empty())
    anchor_.travel(
        (trajectory_.back().pose.translation() - map_offset_ - T.translation()).norm());
  Eigen::Isometry3d T_enu = T;
  T_enu.translation() += map_offset_;
  trajectory_.push_back({frame.stamp, T_enu});
  if (insert) {
    pcl::PointCloud<pcl::PointXYZ> in_map;
    pcl::transformPointCloud(*scan.full, in_map, T.matrix().cast<float>());
    report.points_inserted = map_->insert(in_map);
    if (incremental_)
      incremental_->addInserted(*map_, T.translation());
  }
  report.map_size = map_->size();
  report.time_update_ms = msSince(t0);
  report.cpu_ms = 1000.0 * double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  have_stamp_ = true;
  last_stamp_ = frame.stamp;
  reports_.push_back(report);
  return report;
}

} // namespace mapper
} // namespace pcl_penalty_icp
