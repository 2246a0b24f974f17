// Trajectory metrics on hand-made trajectories with known answers.
#include <pcl_penalty_icp/eval/trajectory_metrics.h>

#include <gtest/gtest.h>

#include <cmath>

using pcl_penalty_icp::io::StampedPose;
namespace eval = pcl_penalty_icp::eval;

namespace {

constexpr double kDeg = M_PI / 180.0;

/// A 40 x 20 m rectangle driven at 1 m per pose, closed (ends where it starts),
/// with a small vertical wave so the positions span 3D.
std::vector<StampedPose>
closedLoop()
{
  std::vector<StampedPose> out;
  const double L = 40.0, W = 20.0;
  const int n = static_cast<int>(2 * (L + W));
  for (int i = 0; i <= n; ++i) {
    double s = i, x, y, yaw;
    if (s <= L) {
      x = s;
      y = 0;
      yaw = 0;
    } else if (s <= L + W) {
      x = L;
      y = s - L;
      yaw = M_PI / 2;
    } else if (s <= 2 * L + W) {
      x = L - (s - L - W);
      y = W;
      yaw = M_PI;
    } else {
      x = 0;
      y = W - (s - 2 * L - W);
      yaw = -M_PI / 2;
    }
    StampedPose p;
    p.stamp = 0.1 * i;
    p.pose.translation() << x, y, 0.5 * std::sin(s / 10.0);
    p.pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
    out.push_back(p);
  }
  return out;
}

/// Straight line along x, 1 m per pose.
std::vector<StampedPose>
straightLine(int n)
{
  std::vector<StampedPose> out;
  for (int i = 0; i < n; ++i) {
    StampedPose p;
    p.stamp = 0.1 * i;
    p.pose.translation() << i, 0, 0;
    out.push_back(p);
  }
  return out;
}

} // namespace

TEST(TrajectoryMetrics, IdenticalTrajectoryHasZeroError)
{
  const auto gt = closedLoop();
  const auto ate = eval::absoluteTrajectoryError(gt, gt, false);
  EXPECT_EQ(ate.matched, gt.size());
  EXPECT_NEAR(ate.rmse_position, 0.0, 1e-12);
  EXPECT_NEAR(ate.rmse_rotation_deg, 0.0, 1e-6);
  EXPECT_NEAR(eval::relativePoseError(gt, gt, 10.0).rmse_translation, 0.0, 1e-9);
}

TEST(TrajectoryMetrics, ShiftedByOneMetreIsOneUnalignedZeroAligned)
{
  const auto gt = closedLoop();
  auto est = gt;
  for (auto& p : est)
    p.pose.translation() += Eigen::Vector3d(0.6, 0.8, 0.0); // |shift| = 1 m
  const auto raw = eval::absoluteTrajectoryError(est, gt, false);
  EXPECT_NEAR(raw.rmse_position, 1.0, 1e-9);
  EXPECT_NEAR(raw.max_position, 1.0, 1e-9);
  EXPECT_NEAR(raw.rmse_rotation_deg, 0.0, 1e-6);
  const auto aligned = eval::absoluteTrajectoryError(est, gt, true);
  EXPECT_NEAR(aligned.rmse_position, 0.0, 1e-6);
  EXPECT_NEAR(aligned.alignment.translation().norm(), 1.0, 1e-6);
  // A rigid shift keeps relative poses: no RPE, no loop gap.
  EXPECT_NEAR(eval::relativePoseError(est, gt, 10.0).rmse_translation, 0.0, 1e-9);
  EXPECT_NEAR(eval::loopClosureGap(est, gt), 0.0, 1e-9);
}

TEST(TrajectoryMetrics, RotatedAndShiftedAlignsToZero)
{
  const auto gt = closedLoop();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ())
                * Eigen::AngleAxisd(5 * kDeg, Eigen::Vector3d::UnitX()))
                   .matrix();
  T.translation() << 100.0, -50.0, 3.0;
  auto est = gt;
  for (auto& p : est)
    p.pose = T * p.pose;
  const auto raw = eval::absoluteTrajectoryError(est, gt, false);
  EXPECT_GT(raw.rmse_position, 10.0);
  EXPECT_NEAR(
      raw.rmse_rotation_deg, Eigen::AngleAxisd(T.linear()).angle() / kDeg, 1e-6);
  const auto aligned = eval::absoluteTrajectoryError(est, gt, true);
  EXPECT_NEAR(aligned.rmse_position, 0.0, 1e-6);
  EXPECT_NEAR(aligned.rmse_rotation_deg, 0.0, 1e-4);
  EXPECT_TRUE(aligned.alignment.isApprox(T.inverse(), 1e-6));
}

TEST(TrajectoryMetrics, AssociatesByStampWithinTolerance)
{
  const auto gt = straightLine(20); // stamps 0, 0.1, ...
  std::vector<StampedPose> est;
  for (int i = 0; i < 20; i += 2) {
    StampedPose p = gt[i];
    p.stamp += 0.005; // within the default 0.02 s
    est.push_back(p);
  }
  StampedPose late = gt.back();
  late.stamp += 5.0; // nothing near: not matched
  est.push_back(late);
  const auto pairs = eval::associateByStamp(est, gt);
  ASSERT_EQ(pairs.size(), 10u);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_EQ(pairs[k].first, k);
    EXPECT_EQ(pairs[k].second, 2 * k);
  }
  EXPECT_EQ(eval::absoluteTrajectoryError(est, gt, false).matched, 10u);
  EXPECT_EQ(eval::absoluteTrajectoryError(est, gt, false, 0.001).matched, 0u);
}

TEST(TrajectoryMetrics, LoopGapOfClosedVersusOpenLoop)
{
  const auto gt = closedLoop();
  EXPECT_NEAR(eval::loopClosureGap(gt, gt), 0.0, 1e-12);
  // Estimate that drifts linearly to a 3-4-0 offset at the end: it does not close.
  auto open = gt;
  const double n = static_cast<double>(open.size() - 1);
  for (std::size_t i = 0; i < open.size(); ++i)
    open[i].pose.translation() += Eigen::Vector3d(3.0, 4.0, 0.0) * (i / n);
  EXPECT_NEAR(eval::loopClosureGap(open, gt), 5.0, 1e-9);
  EXPECT_TRUE(eval::loopClosureGapVector(open, gt).isApprox(Eigen::Vector3d(3, 4, 0)));
  // An open ground truth (a straight line) matched exactly has no gap either.
  const auto line = straightLine(50);
  EXPECT_NEAR(eval::loopClosureGap(line, line), 0.0, 1e-12);
}

TEST(TrajectoryMetrics, RpeOnKnownScaleDrift)
{
  // The estimate travels 1% too far: 0.1 m error per 10 m, 1 m per 100 m.
  const auto gt = straightLine(301);
  auto est = gt;
  for (auto& p : est)
    p.pose.translation() *= 1.01;
  const auto r10 = eval::relativePoseError(est, gt, 10.0);
  EXPECT_EQ(r10.segments, 291u);
  EXPECT_NEAR(r10.rmse_translation, 0.1, 1e-9);
  EXPECT_NEAR(r10.mean_translation_percent, 1.0, 1e-7);
  EXPECT_NEAR(r10.rmse_rotation_deg, 0.0, 1e-6);
  const auto r100 = eval::relativePoseError(est, gt, 100.0);
  EXPECT_NEAR(r100.rmse_translation, 1.0, 1e-9);
  EXPECT_NEAR(eval::relativePoseError(est, gt, 1000.0).segments, 0u, 0);
}

TEST(TrajectoryMetrics, RpeOnKnownHeadingDrift)
{
  // Heading error grows by 0.1 deg per metre: 1 deg per 10 m segment.
  const auto gt = straightLine(101);
  auto est = gt;
  for (std::size_t i = 0; i < est.size(); ++i)
    est[i].pose.linear()
        = Eigen::AngleAxisd(0.1 * kDeg * i, Eigen::Vector3d::UnitZ()).matrix();
  const auto r = eval::relativePoseError(est, gt, 10.0);
  EXPECT_NEAR(r.rmse_rotation_deg, 1.0, 1e-6);
  EXPECT_NEAR(r.max_rotation_deg, 1.0, 1e-6);
}

TEST(TrajectoryMetrics, PitchAndRollSeriesSeeOnlyTheirAxis)
{
  // Tilted sensor mount (27 deg about y) on a loop; the estimate pitches up by a
  // growing angle in the heading frame; roll stays 0.
  const auto body = closedLoop();
  const Eigen::Matrix3d mount
      = Eigen::AngleAxisd(27 * kDeg, Eigen::Vector3d::UnitY()).matrix();
  auto gt = body, est = body;
  for (std::size_t i = 0; i < body.size(); ++i) {
    const Eigen::Matrix3d R_body = body[i].pose.linear();
    gt[i].pose.linear() = R_body * mount;
    // Nose up by a = rotation about the body's lateral axis by -a.
    const double a = 0.02 * kDeg * i;
    est[i].pose.linear()
        = R_body * Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitY()).matrix() * mount;
  }
  const auto pitch = eval::pitchErrorSeries(est, gt);
  const auto roll = eval::rollErrorSeries(est, gt);
  ASSERT_EQ(pitch.size(), gt.size());
  for (std::size_t i = 0; i < pitch.size(); ++i) {
    EXPECT_NEAR(pitch[i].first, eval::travelledDistance(gt)[i], 1e-9);
    EXPECT_NEAR(pitch[i].second, 0.02 * i, 1e-6);
    EXPECT_NEAR(roll[i].second, 0.0, 1e-6);
  }
  EXPECT_NEAR(
      eval::seriesRms({{0.0, 3.0}, {1.0, -3.0}, {5.0, 100.0}}, 0.0, 2.0), 3.0, 1e-12);
}

TEST(TrajectoryMetrics, EmptyInputsGiveZeros)
{
  const std::vector<StampedPose> none;
  const auto gt = straightLine(5);
  EXPECT_EQ(eval::absoluteTrajectoryError(none, gt, true).matched, 0u);
  EXPECT_EQ(eval::absoluteTrajectoryError(gt, none, true).rmse_position, 0.0);
  EXPECT_EQ(eval::relativePoseError(none, gt, 10.0).segments, 0u);
  EXPECT_EQ(eval::loopClosureGap(none, gt), 0.0);
  EXPECT_TRUE(eval::pitchErrorSeries(none, gt).empty());
}

TEST(TrajectoryMetrics, StepElevationIsTheMountTiltWhateverTheSlope)
{
  // A drive over a hill (the loop's vertical wave): the body points along each step,
  // pitched with the road; the sensor is mounted 2 deg nose down. Seen in the sensor
  // frame, every step climbs at the mount's 2 deg.
  auto body = closedLoop();
  for (std::size_t i = 0; i + 1 < body.size(); ++i) {
    const Eigen::Vector3d d
        = body[i + 1].pose.translation() - body[i].pose.translation();
    const double yaw = std::atan2(d.y(), d.x());
    const double road = std::atan2(d.z(), std::hypot(d.x(), d.y()));
    // Nose up by `road` = rotation about the body's lateral (y) axis by -road.
    body[i].pose.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())
                             * Eigen::AngleAxisd(-road, Eigen::Vector3d::UnitY()))
                                .matrix();
  }
  body.pop_back(); // its attitude was not set
  const Eigen::Matrix3d mount
      = Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d::UnitY()).matrix(); // nose down
  auto sensor = body;
  for (auto& p : sensor)
    p.pose.linear() = p.pose.linear() * mount;
  const auto elevation = eval::stepElevationDeg(sensor);
  ASSERT_EQ(elevation.size(), sensor.size() - 1);
  for (double e : elevation)
    EXPECT_NEAR(e, 2.0, 1e-9);

  // A height drift the attitude does not show: the same poses climbing 1 cm more per
  // metre add atan(0.01) to every step.
  auto drifting = sensor;
  for (std::size_t i = 0; i < drifting.size(); ++i)
    drifting[i].pose.translation().z() += 0.01 * static_cast<double>(i);
  const auto drifted = eval::stepElevationDeg(drifting);
  ASSERT_EQ(drifted.size(), elevation.size());
  double mean = 0.0;
  for (std::size_t i = 0; i < drifted.size(); ++i)
    mean += (drifted[i] - elevation[i]) / static_cast<double>(drifted.size());
  // Steps are 1 m long, the extra rise 1 cm each, seen from a tilt of a few degrees.
  EXPECT_NEAR(mean, std::atan(0.01) / kDeg, 0.02);

  // At rest the direction is noise: steps under min_step_m are skipped.
  auto resting = straightLine(5);
  resting[2].pose.translation()
      = resting[1].pose.translation() + Eigen::Vector3d(0.1, 0, 0.1);
  resting[3].pose.translation()
      = resting[2].pose.translation() + Eigen::Vector3d(1, 0, 0);
  resting[4].pose.translation()
      = resting[3].pose.translation() + Eigen::Vector3d(1, 0, 0);
  EXPECT_EQ(eval::stepElevationDeg(resting).size(), 3u);
  EXPECT_TRUE(eval::stepElevationDeg({}).empty());
}

TEST(TrajectoryMetrics, AteSplitSeparatesHeightFromTheRest)
{
  // An estimate 0.3 m above a flat ground truth and 0.04 m to its side, along a
  // tilted up axis: the split gives each back, and their squares add to the ATE's.
  const Eigen::Vector3d up = Eigen::Vector3d(0.02, -0.03, 1.0).normalized();
  const Eigen::Vector3d side = up.cross(Eigen::Vector3d::UnitX()).normalized();
  const auto gt = straightLine(20);
  auto est = gt;
  for (auto& p : est)
    p.pose.translation() += 0.3 * up + 0.04 * side;
  const auto split = eval::absoluteTrajectoryErrorSplit(est, gt, 7.0 * up);
  EXPECT_EQ(split.matched, gt.size());
  EXPECT_NEAR(split.rmse_along, 0.3, 1e-12);
  EXPECT_NEAR(split.rmse_across, 0.04, 1e-12);
  const double ate = eval::absoluteTrajectoryError(est, gt, false).rmse_position;
  EXPECT_NEAR(split.rmse_along * split.rmse_along
                  + split.rmse_across * split.rmse_across,
              ate * ate,
              1e-12);
  EXPECT_THROW(eval::absoluteTrajectoryErrorSplit(est, gt, Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(eval::absoluteTrajectoryErrorSplit(est, gt, Eigen::Vector3d(NAN, 0, 1)),
               std::invalid_argument);
  EXPECT_EQ(eval::absoluteTrajectoryErrorSplit({}, gt, up).matched, 0u);
}
