// The prior (PoseFilter + MahalanobisGate + mode table): the fix gate, the
// registration gate, fixes of every grade, and the recovery of a precise fix after a
// degraded stretch.
#include <pcl_penalty_icp/mapper/prior.h>

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

namespace mp = pcl_penalty_icp::mapper;
namespace io = pcl_penalty_icp::io;

namespace {

io::Frame
frameWithFix(double stamp, const Eigen::Vector3d& p, double sigma)
{
  io::Frame f;
  f.stamp = stamp;
  io::GnssFix fix;
  fix.stamp = stamp;
  fix.position_enu = p;
  fix.covariance = sigma * sigma * Eigen::Matrix3d::Identity();
  f.gnss = fix;
  return f;
}

const Eigen::Matrix3d kRegistration = 0.05 * 0.05 * Eigen::Matrix3d::Identity();

} // namespace

TEST(Prior, AJumpOfTheFixesIsAcceptedOnTheStatedEvidence)
{
  // Prior mode, RTK-quality fixes: the platform stands at the origin, then the fixes
  // jump 50 m and stay there (say, the first fixes were a multipath outlier). The gate
  // rejects the first two and accepts the third, when gate.evidence (3)
  // innovations in a row agree with each other.
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Prior;
  ASSERT_EQ(config.gate.evidence, 3);
  mp::Prior prior(
      config.prior, config.gate, config.penalties, config.mode, io::Extrinsics());
  std::vector<bool> rejected, reacquired;
  std::vector<double> x;
  for (int k = 0; k < 7; ++k) {
    const io::Frame f
        = frameWithFix(k, Eigen::Vector3d(k < 2 ? 0.0 : 50.0, 0, 0), 0.01);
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
  EXPECT_NEAR(x[3], 0.0, 0.05); // held at the prediction while rejecting
  EXPECT_NEAR(x[4], 50.0, 0.05);
  EXPECT_NEAR(x[6], 50.0, 0.05);
  config.gate.evidence = 0;
  EXPECT_THROW(
      mp::Prior(
          config.prior, config.gate, config.penalties, config.mode, io::Extrinsics()),
      std::invalid_argument);
}

TEST(Prior, OneOutlierFixIsRejectedAndSingleGradeFixesAreAllUsed)
{
  // Driving at 10 m/s, fixes at 10 Hz. RTK (2 cm): one fix 8 m off is rejected and
  // moves nothing. Single grade (sigma 1.5 m, white here): every fix is used through
  // its covariance, none is dropped for being imprecise, and the filter's position is
  // better than the fixes'.
  for (double sigma : {0.02, 1.5}) {
    mp::MapperConfig config;
    config.mode = mp::MapperMode::Prior;
    mp::Prior prior(
        config.prior, config.gate, config.penalties, config.mode, io::Extrinsics());
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, sigma);
    double err2_fix = 0.0, err2_prior = 0.0;
    int used = 0;
    const int outlier = 40;
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector3d truth(1.0 * k, 0, 0);
      Eigen::Vector3d z = truth + Eigen::Vector3d(n(rng), n(rng), n(rng));
      if (sigma < 0.1 && k == outlier)
        z.y() += 8.0;
      const io::Frame f = frameWithFix(0.1 * k, z, sigma);
      const mp::PriorEstimate est = prior.predict(f);
      used += est.gnss ? 1 : 0;
      if (sigma < 0.1 && k == outlier) {
        EXPECT_TRUE(est.gnss_rejected);
        EXPECT_NEAR(est.T_map_scan.translation().y(), 0.0, 0.05);
      }
      if (k >= 20) {
        err2_fix += (z - truth).squaredNorm();
        err2_prior += (est.T_map_scan.translation() - truth).squaredNorm();
      }
      prior.update(f, est, est.T_map_scan);
    }
    if (sigma < 0.1) {
      EXPECT_EQ(used, 199);
    } else {
      EXPECT_EQ(used, 200);
      EXPECT_LT(err2_prior, 0.5 * err2_fix);
    }
  }
}

TEST(Prior, BaselineFollowsTheRegistrationsAndIgnoresTheFixes)
{
  // Baseline (ICP, no penalty: its row uses no fix): the registrations drift 2 cm per
  // metre sideways from RTK fixes 1 m apart. The prediction follows the registrations,
  // fixes are neither penalties nor updates, and the gate does not judge them. (With
  // fixes in its filter a baseline whose map starts rotated by an unknown magnetic
  // heading offset was pulled off its own map: test_deskew_mapping.)
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Baseline;
  mp::Prior prior(
      config.prior, config.gate, config.penalties, config.mode, io::Extrinsics());
  for (int k = 0; k < 150; ++k) {
    const io::Frame f = frameWithFix(0.1 * k, Eigen::Vector3d(k, 0, 0), 0.02);
    const mp::PriorEstimate est = prior.predict(f);
    EXPECT_FALSE(est.gnss_rejected) << "scan " << k;
    EXPECT_EQ(est.gnss.has_value(), k == 0) << "scan " << k; // the first places the map
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(k, 0.02 * k, 0);
    if (k > 5) {
      EXPECT_NEAR(est.T_map_scan.translation().y(), 0.02 * k, 0.05) << "scan " << k;
    }
    EXPECT_TRUE(prior.acceptsRegistration(
        est, T, 1e-6 * Eigen::Matrix3d::Identity(), kRegistration));
    prior.update(f, est, T, kRegistration);
  }
  EXPECT_NEAR(prior.filter().mapOffset().norm(), 0.0, 1e-9);
}

TEST(Prior, RegistrationOutsideTheGateIsRejected)
{
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Penalty;
  mp::Prior prior(
      config.prior, config.gate, config.penalties, config.mode, io::Extrinsics());
  mp::PriorEstimate est;
  for (int k = 0; k < 30; ++k) {
    const io::Frame f = frameWithFix(0.1 * k, Eigen::Vector3d(0.5 * k, 0, 0), 0.02);
    est = prior.predict(f);
    prior.update(f, est, est.T_map_scan, kRegistration);
  }
  const io::Frame f = frameWithFix(3.0, Eigen::Vector3d(15.0, 0, 0), 0.02);
  est = prior.predict(f);
  const Eigen::Matrix3d C_rot = 1e-6 * Eigen::Matrix3d::Identity();
  Eigen::Isometry3d T = est.T_map_scan;
  T.translation().x() += 0.1; // an ordinary correction
  EXPECT_TRUE(prior.acceptsRegistration(est, T, C_rot, kRegistration));
  T.translation().x() += 2.0; // a wrong basin
  std::string why;
  EXPECT_FALSE(prior.acceptsRegistration(est, T, C_rot, kRegistration, &why));
  EXPECT_NE(why.find("outside the gate"), std::string::npos) << why;
  T = est.T_map_scan;
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix()
               * T.linear(); // 17 deg within 0.1 s
  EXPECT_FALSE(prior.acceptsRegistration(est, T, C_rot, kRegistration));
}

TEST(Prior, PreciseFixesAfterADegradedStretchAreUsedAgain)
{
  // Penalty mode: 60 s of single-grade fixes (sigma 1.5 m) that sit 4 m east of the
  // map (the map followed them only loosely), then RTK comes back at the same place.
  // The registrations pin the position; the filter's map offset b absorbs the 4 m,
  // so the precise fixes pass the gate (at once, or on evidence) and are penalties
  // again; the position is not thrown to them.
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Penalty;
  mp::Prior prior(
      config.prior, config.gate, config.penalties, config.mode, io::Extrinsics());
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  int rtk_used = 0, rtk_seen = 0;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero(); // the map frame's origin: scan 0
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  for (int k = 0; k < 700; ++k) {
    const bool rtk = k >= 600;
    const double sigma = rtk ? 0.02 : 1.5;
    const Eigen::Vector3d truth(1.0 * k, 0, 0);
    Eigen::Vector3d z = truth + Eigen::Vector3d(k < 100 ? 0.0 : 4.0, 0, 0);
    z += sigma * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const io::Frame f = frameWithFix(0.1 * k, z, sigma);
    const mp::PriorEstimate est = prior.predict(f);
    if (k == 0)
      p0 = est.T_map_scan.translation();
    if (rtk) {
      ++rtk_seen;
      rtk_used += est.gnss ? 1 : 0;
    }
    Eigen::Isometry3d T = est.T_map_scan;
    T.translation() = p0 + truth; // where the registration puts the scan in the map
    offset = truth + Eigen::Vector3d(4.0, 0, 0) - T.translation();
    if (k > 0) {
      EXPECT_TRUE(prior.acceptsRegistration(
          est, T, 1e-6 * Eigen::Matrix3d::Identity(), kRegistration))
          << "scan " << k;
    }
    prior.update(f, est, T, kRegistration);
  }
  EXPECT_GE(rtk_used, rtk_seen - 3);
  EXPECT_NEAR((prior.filter().mapOffset() - offset).norm(), 0.0, 0.1);
}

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

namespace {

/// The prior of `config` with a true-heading IMU (the map is not rotated).
mp::Prior
trueHeadingPrior(const mp::MapperConfig& config)
{
  mp::Prior prior(
      config.prior, config.gate, config.penalties, config.mode, io::Extrinsics());
  prior.heading().setOffset(0.0, true);
  return prior;
}

/// The scan of `est` registered exactly at `position` (map frame): after the first
/// scan the gate must accept it and the prior learns from it; then the update.
void
registerAt(mp::Prior& prior,
           const io::Frame& f,
           const mp::PriorEstimate& est,
           const Eigen::Vector3d& position,
           bool first)
{
  Eigen::Isometry3d T = est.T_map_scan;
  T.translation() = position;
  if (!first) {
    EXPECT_TRUE(prior.acceptsRegistration(
        est, T, 1e-6 * Eigen::Matrix3d::Identity(), kRegistration))
        << "scan at " << f.stamp;
    prior.learnMotionNoise(T, kRegistration);
  }
  prior.update(f, est, T, kRegistration);
}

/// Penalty mode, a platform at 1 m/s with scans 1 s apart and single-grade fixes
/// (sigma 1 m, white), registered exactly; at scan 80 the fix is 6 m off sideways (a
/// multipath outlier). Returns that scan's estimate.
mp::PriorEstimate
slowPlatformWithOutlierFix(const mp::MapperConfig& config)
{
  mp::Prior prior = trueHeadingPrior(config);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  mp::PriorEstimate out;
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 80; ++k) {
    const Eigen::Vector3d truth(1.0 * k, 0.0, 0.0);
    Eigen::Vector3d z = truth + Eigen::Vector3d(n(rng), n(rng), n(rng));
    if (k == 80)
      z = truth + Eigen::Vector3d(0.0, 6.0, 0.0);
    const io::Frame f = frameWithFix(k, z, 1.0);
    mp::PriorEstimate est = prior.predict(f);
    if (k == 0)
      p0 = est.T_map_scan.translation();
    if (k == 80)
      return est;
    registerAt(prior, f, est, p0 + truth, k == 0);
  }
  return out;
}

} // namespace

TEST(Prior, LearntMotionNoiseRejectsAFixMetresOffOnASlowPlatform)
{
  // With prior.accel_sigma (2 m/s^2) the prediction of a scan 1 s ahead is +-1 m, so
  // a fix 6 m off with sigma 1 m is inside the 5-sigma gate and drags the ICP's start
  // metres off the map (the forest preset lost track this way). The registrations
  // show the platform's real acceleration noise (here none): predicted with it, the
  // same fix is rejected and the start stays on the map.
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Penalty;
  const mp::PriorEstimate learnt = slowPlatformWithOutlierFix(config);
  EXPECT_TRUE(learnt.gnss_rejected);
  EXPECT_NEAR(learnt.T_map_scan.translation().y(), 0.0, 0.1);
  config.prior.accel_sigma_min = config.prior.accel_sigma; // nothing learnt
  const mp::PriorEstimate fixed = slowPlatformWithOutlierFix(config);
  EXPECT_FALSE(fixed.gnss_rejected);
  EXPECT_GT(std::abs(fixed.T_map_scan.translation().y()), 1.0);
}

TEST(Prior, AManoeuvreTheLearntNoiseMissedIsStillAccepted)
{
  // After 60 s of smooth motion the learnt noise is at its floor; then the platform
  // brakes at 2 m/s^2 for one second (1 m short of the prediction). The registration
  // gate judges against the configured bound, so the registration is accepted, and
  // the learnt noise rises with it.
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Penalty;
  mp::Prior prior = trueHeadingPrior(config);
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  double x = 0.0;
  for (int k = 0; k <= 61; ++k) {
    x += k == 61 ? 1.0 : 2.0; // the last second: braking from 2 m/s to 0
    const io::Frame f = frameWithFix(k, Eigen::Vector3d(x, 0, 0), 1.0);
    const mp::PriorEstimate est = prior.predict(f);
    if (k == 0)
      p0 = est.T_map_scan.translation();
    if (k == 61) {
      EXPECT_NEAR(prior.accelSigma(), config.prior.accel_sigma_min, 1e-9);
    }
    registerAt(prior, f, est, p0 + Eigen::Vector3d(x, 0, 0), k == 0);
  }
  prior.predict(frameWithFix(62, Eigen::Vector3d(121, 0, 0), 1.0));
  EXPECT_GT(prior.accelSigma(), 2.0 * config.prior.accel_sigma_min);
}

TEST(Prior, StandingStillTeachesNothingAboutTheAcceleration)
{
  // 30 s standing (registrations exactly where predicted), then driving: the noise
  // stays at the configured bound while the platform stands (a platform at rest says
  // nothing of how hard it drives off: learnt at rest, the prediction held a baseline
  // on skidoo's open plateau at its start for good), and is learnt once it moves.
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Penalty;
  mp::Prior prior = trueHeadingPrior(config);
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  for (int k = 0; k <= 90; ++k) {
    const double x = k <= 30 ? 0.0 : 2.0 * (k - 30);
    const io::Frame f = frameWithFix(k, Eigen::Vector3d(x, 0, 0), 1.0);
    const mp::PriorEstimate est = prior.predict(f);
    if (k == 0)
      p0 = est.T_map_scan.translation();
    if (k <= 31) {
      EXPECT_DOUBLE_EQ(prior.accelSigma(), config.prior.accel_sigma) << "scan " << k;
    }
    registerAt(prior, f, est, p0 + Eigen::Vector3d(x, 0, 0), k == 0);
  }
  EXPECT_LT(prior.accelSigma(), 0.5 * config.prior.accel_sigma);
}
