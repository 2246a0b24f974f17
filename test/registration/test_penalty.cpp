// Penalty construction, validation, decomposition (eq. 3) and the builders.
#include <pcl_penalty_icp/penalty.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>

using namespace pcl_penalty_icp;

namespace {
Eigen::Matrix3d
randomSpd(std::mt19937& rng)
{
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Matrix3d A;
  for (int i = 0; i < 9; ++i)
    A(i / 3, i % 3) = u(rng);
  return A * A.transpose() + 0.05 * Eigen::Matrix3d::Identity();
}
} // namespace

TEST(Penalty, DecompositionEqualsMahalanobis)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix3d W = randomSpd(rng);
    const Eigen::Vector3d e(u(rng), u(rng), u(rng));
    Penalty p(e, Eigen::Vector3d::Zero(), W); // e = q - T p with T = I
    double sum = 0;
    for (int i = 0; i < 3; ++i) {
      const double proj = e.dot(p.eigenvectors().col(i));
      sum += proj * proj / p.eigenvalues()(i);
    }
    const double expected = e.dot(W.inverse() * e);
    EXPECT_NEAR(sum, expected, 1e-9 * std::max(1.0, expected));
    EXPECT_NEAR(p.mahalanobisSquared(Eigen::Isometry3d::Identity()),
                expected,
                1e-9 * std::max(1.0, expected));
  }
}

TEST(Penalty, RejectsBadCovariance)
{
  const Eigen::Vector3d q(1, 2, 3), p(0, 0, 0);
  Eigen::Matrix3d nonsym = Eigen::Matrix3d::Identity();
  nonsym(0, 1) = 0.5;
  EXPECT_THROW(Penalty(q, p, nonsym), std::invalid_argument);
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Penalty(q, p, nan), std::invalid_argument);
  Eigen::Matrix3d indefinite = Eigen::Matrix3d::Identity();
  indefinite(1, 1) = -0.1;
  EXPECT_THROW(Penalty(q, p, indefinite), std::invalid_argument);
  EXPECT_THROW(Penalty(q, p, Eigen::Matrix3d::Zero()), std::invalid_argument);
  EXPECT_THROW(Penalty(Eigen::Vector3d(NAN, 0, 0), p, Eigen::Matrix3d::Identity()),
               std::invalid_argument);
  try {
    Penalty(q, p, indefinite);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("positive-definite"), std::string::npos);
  }
  EXPECT_NO_THROW(Penalty(q, p, Eigen::Vector3d(1e-4, 1e-4, 4e-4).asDiagonal()));
}

TEST(Penalty, GnssPenaltyPlacesAntenna)
{
  const Eigen::Vector3d antenna(10, 20, 3), lever(0.2, 0, 1.1);
  const Eigen::Matrix3d cov = Eigen::Vector3d(4e-4, 4e-4, 1.6e-3).asDiagonal();
  const Penalty p = makeGnssPenalty(antenna, cov, lever);
  EXPECT_TRUE(p.pointMap().isApprox(antenna));
  EXPECT_TRUE(p.pointScan().isApprox(lever));
  // The pose that puts the antenna at the fix has zero penalty.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = antenna - lever;
  EXPECT_NEAR(p.mahalanobisSquared(T), 0.0, 1e-12);
}

namespace {
struct ImuPose
{
  Eigen::Quaterniond R;
  Eigen::Vector3d lever, antenna;
  Eigen::Isometry3d T;
  /// The same pose pitched by `angle` about the antenna.
  Eigen::Isometry3d
  pitched(double angle) const
  {
    Eigen::Isometry3d Tp = T;
    Tp.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()) * T.linear();
    Tp.translation() = antenna - Tp.linear() * lever;
    return Tp;
  }
};
ImuPose
imuPose()
{
  ImuPose p;
  p.R = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ())
        * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY())
        * Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitX());
  p.lever = {0.1, -0.2, 0.9};
  p.antenna = {5, -3, 2};
  p.T = Eigen::Isometry3d::Identity();
  p.T.linear() = p.R.toRotationMatrix();
  p.T.translation() = p.antenna - p.T.linear() * p.lever;
  return p;
}
} // namespace

TEST(Penalty, DirectionPenaltyIgnoresTranslation)
{
  const Eigen::Quaterniond R(
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d d_scan(1, -2, 0.5);
  const Penalty d
      = Penalty::direction(R * d_scan, d_scan, 1e-4 * Eigen::Matrix3d::Identity());
  EXPECT_TRUE(d.isDirection());
  EXPECT_EQ(d.kind(), Penalty::Kind::Direction);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R.toRotationMatrix();
  EXPECT_NEAR(d.mahalanobisSquared(T), 0.0, 1e-12);
  T.translation() = Eigen::Vector3d(100, -50, 7);
  EXPECT_NEAR(d.mahalanobisSquared(T), 0.0, 1e-12);
  T.linear()
      = (Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()) * R).toRotationMatrix();
  EXPECT_GT(d.mahalanobisSquared(T), 1.0);
  EXPECT_FALSE(makeGnssPenalty({1, 2, 3}, Eigen::Matrix3d::Identity()).isDirection());
  EXPECT_THROW(Penalty::direction(d_scan, d_scan, -Eigen::Matrix3d::Identity()),
               std::invalid_argument);
}

TEST(Penalty, AttitudePenaltiesCoincideAtTheImuPose)
{
  const ImuPose ip = imuPose();
  for (const bool correlated : {true, false}) {
    AttitudePenaltyConfig cfg;
    cfg.gravity_arm = 7;
    cfg.heading_arm = 12;
    cfg.correlated = correlated;
    const Penalties ps = makeGnssAttitudePenalties(
        ip.antenna, 1e-4 * Eigen::Matrix3d::Identity(), ip.lever, ip.R, cfg);
    ASSERT_EQ(ps.size(), 3u);
    for (const auto& p : ps)
      EXPECT_NEAR(p.mahalanobisSquared(ip.T), 0.0, 1e-9);
    EXPECT_FALSE(ps[0].isDirection());
    EXPECT_EQ(ps[1].isDirection(), correlated);
    EXPECT_EQ(ps[2].isDirection(), correlated);
    // Offsets from the antenna (a direction penalty holds the offset itself).
    const Eigen::Vector3d below = correlated
                                      ? ps[1].pointMap()
                                      : Eigen::Vector3d(ps[1].pointMap() - ip.antenna);
    const Eigen::Vector3d ahead = correlated
                                      ? ps[2].pointMap()
                                      : Eigen::Vector3d(ps[2].pointMap() - ip.antenna);
    EXPECT_NEAR(below.norm(), 7.0, 1e-12);
    EXPECT_NEAR(below.normalized().z(), -1.0, 1e-12);
    EXPECT_NEAR(ahead.norm(), 12.0, 1e-12);
    EXPECT_NEAR(ahead.z(), 0.0, 1e-12);
    // A pitched pose violates the gravity point; the GNSS point alone does not see it.
    const Eigen::Isometry3d Tp = ip.pitched(0.02);
    EXPECT_NEAR(ps[0].mahalanobisSquared(Tp), 0.0, 1e-9);
    EXPECT_GT(ps[1].mahalanobisSquared(Tp), 10.0);
  }
}

TEST(Penalty, CorrelatedAttitudeKeepsItsWeightUnderAPoorFix)
{
  // A Single fix (sigma 3 m): 0.5 deg of pitch is 30 IMU sigmas. The correlated set
  // sees it as such; the paper's independent points, whose covariance inherits the
  // fix's, hardly see it.
  const ImuPose ip = imuPose();
  const Eigen::Matrix3d W = Eigen::Vector3d(9, 9, 16).asDiagonal();
  const Eigen::Isometry3d Tp = ip.pitched(0.5 * M_PI / 180);
  AttitudePenaltyConfig cfg;
  const Penalties corr = makeGnssAttitudePenalties(ip.antenna, W, ip.lever, ip.R, cfg);
  cfg.correlated = false;
  const Penalties indep = makeGnssAttitudePenalties(ip.antenna, W, ip.lever, ip.R, cfg);
  const double expected = std::pow(0.5 * M_PI / 180 / cfg.roll_pitch_stddev, 2);
  EXPECT_NEAR(corr[1].mahalanobisSquared(Tp), expected, 0.05 * expected);
  EXPECT_LT(indep[1].mahalanobisSquared(Tp), 0.01 * expected);
  // Translation alone: the correlated attitude terms do not pull on it.
  Eigen::Isometry3d Tt = ip.T;
  Tt.translation() += Eigen::Vector3d(2, -1, 3);
  EXPECT_NEAR(corr[1].mahalanobisSquared(Tt), 0.0, 1e-9);
  EXPECT_NEAR(corr[2].mahalanobisSquared(Tt), 0.0, 1e-9);
  EXPECT_GT(indep[1].mahalanobisSquared(Tt), 0.5);
}

TEST(Penalty, AttitudeBuilderRejectsBadInput)
{
  const Eigen::Quaterniond R = imuPose().R;
  const Eigen::Vector3d lever(0.1, -0.2, 0.9), antenna(5, -3, 2);
  EXPECT_THROW(makeGnssAttitudePenalties(antenna,
                                         Eigen::Matrix3d::Identity(),
                                         lever,
                                         R,
                                         AttitudePenaltyConfig{-1, 10, 0.01, 0.01}),
               std::invalid_argument);
}
