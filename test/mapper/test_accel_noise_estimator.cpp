// AccelNoiseEstimator (F6): the acceleration noise of the prior's constant-velocity
// prediction learnt from the registrations' innovations.
#include <pcl_penalty_icp/mapper/accel_noise_estimator.h>
#include <pcl_penalty_icp/mapper/pose_filter.h>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <limits>

#include <random>

namespace mp = pcl_penalty_icp::mapper;

namespace {

struct Learnt
{
  double sigma = 0.0; ///< the estimate at the end
  double nees = 0.0;  ///< mean NEES per dof of (p, v) over the second half
};

/// A platform under white acceleration `true_sigma` (the F2 model), registrations of
/// p every dt with sigma 5 cm; the filter predicts with the estimate, bounded by
/// [0.05, 2] m/s^2 and starting at 2.
Learnt
learn(double true_sigma, double dt, std::uint32_t seed)
{
  mp::PoseFilterNoise noise;
  noise.accel_sigma = 2.0;
  noise.accel_sigma_bound = 2.0;
  noise.map_drift_sigma = 0.0;
  mp::PoseFilter f(noise);
  mp::AccelNoiseEstimator est(0.05, 2.0);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto gauss3 = [&](double s) {
    return Eigen::Vector3d(s * n01(rng), s * n01(rng), s * n01(rng));
  };
  const double sigma_reg = 0.05;
  const Eigen::Matrix3d R = sigma_reg * sigma_reg * Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v(1.0, 0.3, 0.0);
  f.initialise(p, R);
  Learnt out;
  int n = 0;
  const int steps = 600;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector3d a = gauss3(true_sigma);
    p += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
    f.setAccelSigma(est.sigma());
    f.predict(dt);
    const Eigen::Vector3d z = p + gauss3(sigma_reg);
    if (f.velocityKnown())
      est.add(f.registrationInnovation(z, R), R, dt, f.accelSigma());
    EXPECT_TRUE(f.updateRegistration(z, R));
    if (k >= steps / 2) {
      Eigen::Matrix<double, 6, 1> e;
      e << f.position() - p, f.velocity() - v;
      out.nees += e.dot(f.covariance().topLeftCorner<6, 6>().ldlt().solve(e)) / 6.0;
      ++n;
    }
  }
  out.sigma = est.sigma();
  out.nees /= n;
  return out;
}

} // namespace

TEST(AccelNoiseEstimator, LearnsThePlatformsAccelerationFromRegistrations)
{
  // A sled at walking pace (0.3 m/s^2) and a car (1 m/s^2), scans 1 s to 0.4 s apart:
  // the estimate (pooled over 10 s, plus one standard error) lands at or a little
  // above the truth, and the filter that predicts with it is consistent (NEES per dof
  // ~ 1) where the configured bound (2 m/s^2) would claim a prediction 7x too wide for
  // the sled. At 10 Hz the acceleration hides under the registrations' noise: the
  // bound is kept.
  for (double truth : {0.3, 1.0})
    for (double dt : {1.0, 0.5, 0.4, 0.1}) {
      double sigma = 0.0, nees = 0.0;
      for (std::uint32_t seed = 1; seed <= 4; ++seed) {
        const Learnt l = learn(truth, dt, seed);
        sigma += l.sigma / 4.0;
        nees += l.nees / 4.0;
      }
      SCOPED_TRACE("true sigma " + std::to_string(truth) + ", dt "
                   + std::to_string(dt));
      if (dt < 0.2) {
        EXPECT_DOUBLE_EQ(sigma, 2.0);
        EXPECT_LT(nees, 1.0);
        continue;
      }
      EXPECT_GT(sigma, 0.95 * truth);
      EXPECT_LT(sigma, 1.5 * truth);
      EXPECT_NEAR(nees, 1.0, 0.25);
    }
}

TEST(AccelNoiseEstimator, BoundsAndNothingLearntWithoutRoom)
{
  // Innovations over dt = 1 s predicted with sigma: S holds its c sigma^2 (c = 1/4).
  const auto innovation = [](double nu, double sigma) {
    mp::Innovation in;
    in.nu = Eigen::Vector3d(nu, 0.0, 0.0);
    in.S = (0.01 + 0.25 * sigma * sigma) * Eigen::Matrix3d::Identity();
    return in;
  };
  const mp::Innovation big = innovation(30.0, 2.0);
  const Eigen::Matrix3d R = 0.01 * Eigen::Matrix3d::Identity();
  mp::AccelNoiseEstimator est(0.1, 2.0);
  EXPECT_DOUBLE_EQ(est.sigma(), 2.0); // before any registration: the bound
  est.add(big, R, 1.0, 2.0);
  EXPECT_DOUBLE_EQ(est.sigma(), 2.0); // clamped to the bound
  for (int k = 0; k < 100; ++k)
    est.add(innovation(0.0, est.sigma()), R, 1.0, est.sigma());
  EXPECT_DOUBLE_EQ(est.sigma(), 0.1); // clamped to the floor
  // Ignored: no time, or a non-finite innovation.
  est.add(big, R, 0.0, 2.0);
  mp::Innovation nan = big;
  nan.nu.x() = std::numeric_limits<double>::quiet_NaN();
  est.add(nan, R, 1.0, 2.0);
  EXPECT_DOUBLE_EQ(est.sigma(), 0.1);
  // sigma_min = sigma_max: nothing is learnt.
  mp::AccelNoiseEstimator fixed(2.0, 2.0);
  for (int k = 0; k < 20; ++k)
    fixed.add(innovation(0.0, 2.0), R, 1.0, 2.0);
  EXPECT_DOUBLE_EQ(fixed.sigma(), 2.0);
}
