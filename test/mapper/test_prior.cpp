// The prior (GNSS + IMU prediction): the fix gate in its three situations.
#include <pcl_penalty_icp/mapper/prior.h>

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace mp = pcl_penalty_icp::mapper;
namespace io = pcl_penalty_icp::io;

namespace {

TEST(Prior, GateAcceptsTheFixAgainAfterRepeatedRejections)
{
  // Prior mode, RTK-quality fixes: the platform stands at the origin, then the fixes
  // jump 50 m (a real jump: say, the first fixes were a multipath outlier). A gate
  // that only widened with age would reject them for ~100 s; after
  // gate.max_rejections in a row the next one is taken.
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Prior;
  ASSERT_EQ(config.gate.max_rejections, 3);
  mp::Prior prior(
      config.prior, config.gate, config.penalties, config.mode, io::Extrinsics());
  io::GnssFix fix;
  fix.covariance = 1e-4 * Eigen::Matrix3d::Identity();
  io::Frame f;
  std::vector<bool> rejected, reacquired;
  std::vector<double> x;
  for (int k = 0; k < 7; ++k) {
    f.stamp = k;
    fix.stamp = k;
    fix.position_enu = Eigen::Vector3d(k < 2 ? 0.0 : 50.0, 0, 0);
    f.gnss = fix;
    const mp::PriorEstimate est = prior.predict(f);
    rejected.push_back(est.gnss_rejected);
    reacquired.push_back(est.gnss_reacquired);
    x.push_back(est.T_map_scan.translation().x());
    prior.update(f, est, est.T_map_scan);
  }
  EXPECT_EQ(rejected,
            (std::vector<bool>{false, false, true, true, false, false, false}));
  EXPECT_EQ(reacquired,
            (std::vector<bool>{false, false, false, false, true, false, false}));
  EXPECT_NEAR(x[3], 0.0, 1e-9); // held at the prediction while rejecting
  EXPECT_NEAR(x[4], 50.0, 1e-9);
  EXPECT_NEAR(x[6], 50.0, 1e-9);
  config.gate.max_rejections = 0;
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

TEST(Prior, BaselineGatesTheFixOnItsMotionNotOnTheDriftedPose)
{
  // Baseline mode, RTK fixes 1 m apart along x; the registered poses (no penalty)
  // drift 0.5 m sideways per scan from them. Gated on the absolute position, the fixes
  // would fail from the fourth scan on (gate 5 sigma + 1 m ~ 1.2 m) and the prior
  // would lose the GNSS increment; gated on their motion they all pass.
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Baseline;
  mp::Prior prior(
      config.prior, config.gate, config.penalties, config.mode, io::Extrinsics());
  io::GnssFix fix;
  fix.covariance = 1e-4 * Eigen::Matrix3d::Identity();
  io::Frame f;
  for (int k = 0; k < 10; ++k) {
    f.stamp = fix.stamp = 0.5 * k;
    fix.position_enu = Eigen::Vector3d(k, 0, 0);
    f.gnss = fix;
    const mp::PriorEstimate est = prior.predict(f);
    EXPECT_FALSE(est.gnss_rejected) << "scan " << k;
    if (k > 0) {
      EXPECT_EQ(est.translation_source, "gnss-increment") << "scan " << k;
    }
    Eigen::Isometry3d T = est.T_map_scan;
    T.translation().y() += 0.5; // the registration drifts sideways
    prior.update(f, est, T);
  }
}

TEST(Prior, FloatFixJumpDoesNotMoveThePriorButRtkIncrementsDo)
{
  // Penalty mode, a fix every 0.4 s (one scan in 4): the platform stands, accelerates
  // at 1 m/s^2 to 4 m/s along x, cruises. RTK float fixes (sigma 0.3 m per horizontal
  // axis) with one multipath jump of 3.4 m that their covariance does not cover:
  // handed to the prior as an increment it would start ICP 3.4 m off, beyond its 1 m
  // correspondence distance. Gated against the constant-velocity motion the jump is
  // rejected (constant velocity instead), and the next fix's increment is taken from
  // the fix before the jump. The other increments, float or RTK, are followed through
  // the acceleration. (An RTK fix 3.4 m off fails the position gate already.)
  constexpr int kJump = 16;
  for (const bool rtk : {false, true}) {
    mp::MapperConfig config;
    config.mode = mp::MapperMode::Penalty;
    mp::Prior prior(
        config.prior, config.gate, config.penalties, config.mode, io::Extrinsics());
    io::GnssFix fix;
    const double s = rtk ? 0.02 : 0.3;
    fix.covariance = Eigen::Vector3d(s * s, s * s, 3 * s * s).asDiagonal();
    io::Frame f;
    double truth = 0.0, v = 0.0;
    for (int k = 0; k < 22; ++k) {
      if (k > 3) {
        const double a = v < 4.0 ? 1.0 : 0.0;
        truth += v * 0.4 + 0.5 * a * 0.16;
        v += a * 0.4;
      }
      f.stamp = fix.stamp = 0.4 * k;
      fix.position_enu
          = Eigen::Vector3d(truth + (k == kJump && !rtk ? 3.4 : 0.0), 0, 0);
      f.gnss = fix;
      const mp::PriorEstimate est = prior.predict(f);
      EXPECT_EQ(est.gnss_increment_rejected, k == kJump && !rtk)
          << "scan " << k << " rtk " << rtk;
      if (k > 0) {
        EXPECT_EQ(est.translation_source,
                  est.gnss_increment_rejected ? "constant-velocity" : "gnss-increment")
            << "scan " << k << " rtk " << rtk;
      }
      // The prior stays within ICP's reach of the truth (its own output is fed back
      // as the registered pose, so errors would accumulate).
      EXPECT_NEAR(
          est.T_map_scan.translation().x(), truth, k == kJump && !rtk ? 0.1 : 1e-9)
          << "scan " << k << " rtk " << rtk;
      prior.update(f, est, est.T_map_scan);
    }
  }
  mp::MapperConfig config;
  config.prior.accel_sigma = 0.0;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config = mp::MapperConfig();
  config.prior.gnss_error_correlation_s = -1.0;
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

} // namespace

TEST(HeadingOffset, FixedOffsetOfATrueHeadingImuIsNeverCorrected)
{
  // RTK fixes along +x while the IMU yaw reads 10 deg: a magnetometer offset of 10
  // deg, which the estimator corrects toward. With the offset fixed (an INS gives
  // true heading) the same track changes nothing.
  mp::MapperConfig config;
  mp::HeadingOffsetEstimator corrected(config.prior), fixed(config.prior);
  corrected.setOffset(0.0);
  fixed.setOffset(0.0, true);
  const Eigen::Quaterniond R(
      Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  io::GnssFix fix;
  fix.covariance = 1e-4 * Eigen::Matrix3d::Identity();
  bool observed = false;
  for (int k = 0; k < 200; ++k) {
    fix.stamp = 0.1 * k;
    fix.position_enu = Eigen::Vector3d(0.5 * k, 0.0, 0.0); // 5 m/s
    observed |= corrected.add(fix, R);
    EXPECT_FALSE(fixed.add(fix, R));
  }
  ASSERT_TRUE(observed);
  EXPECT_GT(corrected.offset(), 5.0 * M_PI / 180.0);
  EXPECT_EQ(fixed.offset(), 0.0);
  EXPECT_EQ(fixed.observations(), 0u);
}
