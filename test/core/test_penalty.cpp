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

TEST(Penalty, AttitudePenaltiesCoincideAtTheImuPose)
{
  const Eigen::Quaterniond R(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ())
                             * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY())
                             * Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d lever(0.1, -0.2, 0.9), antenna(5, -3, 2);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R.toRotationMatrix();
  T.translation() = antenna - T.linear() * lever;
  AttitudePenaltyConfig cfg;
  cfg.gravity_arm = 7;
  cfg.heading_arm = 12;
  const Penalties ps = makeGnssAttitudePenalties(
      antenna, 1e-4 * Eigen::Matrix3d::Identity(), lever, R, cfg);
  ASSERT_EQ(ps.size(), 3u);
  for (const auto& p : ps)
    EXPECT_NEAR(p.mahalanobisSquared(T), 0.0, 1e-9);
  EXPECT_NEAR((ps[1].pointMap() - antenna).norm(), 7.0, 1e-12);
  EXPECT_NEAR((ps[1].pointMap() - antenna).normalized().z(), -1.0, 1e-12);
  EXPECT_NEAR((ps[2].pointMap() - antenna).norm(), 12.0, 1e-12);
  EXPECT_NEAR((ps[2].pointMap() - antenna).z(), 0.0, 1e-12);
  // A pitched pose violates the gravity point; the GNSS point alone does not see it.
  Eigen::Isometry3d Tp = T;
  Tp.linear() = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()) * T.linear();
  Tp.translation() = antenna - Tp.linear() * lever;
  EXPECT_NEAR(ps[0].mahalanobisSquared(Tp), 0.0, 1e-9);
  EXPECT_GT(ps[1].mahalanobisSquared(Tp), 10.0);
  EXPECT_THROW(makeGnssAttitudePenalties(antenna,
                                         Eigen::Matrix3d::Identity(),
                                         lever,
                                         R,
                                         AttitudePenaltyConfig{-1, 10, 0.01, 0.01}),
               std::invalid_argument);
}
