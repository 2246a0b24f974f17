// fitMapAlignment (map_alignment.h, A1-A3): the map frame's turn about the vertical
// and translation into ENU, from registered antennas and their fixes.
#include <pcl_penalty_icp/mapper/map_alignment.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace mp = pcl_penalty_icp::mapper;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kFree = std::numeric_limits<double>::infinity();

/// An L-shaped track (100 m east, then 60 m north, a pair every metre) whose fixes are
/// the antennas turned by `yaw` about the vertical, shifted by `t`, plus white noise
/// of `sigma_h` (horizontal) and 2 sigma_h (vertical), reported as such (at least
/// 1 mm).
std::vector<mp::AlignmentPair>
lTrack(double yaw, const Eigen::Vector3d& t, double sigma_h, unsigned seed = 7)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Matrix3d R(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d s(sigma_h, sigma_h, 2.0 * sigma_h);
  const Eigen::Vector3d reported = s.cwiseMax(1e-3);
  std::vector<mp::AlignmentPair> pairs;
  for (int i = 0; i <= 160; ++i) {
    const Eigen::Vector3d a = i <= 100 ? Eigen::Vector3d(i, 0.0, 0.1 * i)
                                       : Eigen::Vector3d(100.0, i - 100.0, 10.0);
    mp::AlignmentPair p;
    p.antenna = a;
    p.fix = R * a + t + Eigen::Vector3d(s.x() * n(rng), s.y() * n(rng), s.z() * n(rng));
    p.covariance = reported.cwiseAbs2().asDiagonal();
    pairs.push_back(p);
  }
  return pairs;
}

} // namespace

TEST(MapAlignment, RecoversTheTurnAndTheShiftWithinItsSigma)
{
  const Eigen::Vector3d t(3.0, -2.0, 0.5);
  const auto pairs = lTrack(0.7 * kDeg, t, 1.5);
  const auto fit = mp::fitMapAlignment(pairs, kFree);
  EXPECT_EQ(fit.pairs, 161u);
  // Started from another turn (the last fit's, as the mapper does), the same optimum.
  EXPECT_NEAR(mp::fitMapAlignment(pairs, kFree, 5.0 * kDeg).yaw, fit.yaw, 1e-9);
  // 1.5 m fixes over a 160 m track: yaw to about 0.1 deg.
  EXPECT_GT(fit.yaw_sigma, 0.02 * kDeg);
  EXPECT_LT(fit.yaw_sigma, 0.3 * kDeg);
  EXPECT_LT(std::abs(fit.yaw - 0.7 * kDeg), 3.0 * fit.yaw_sigma) << fit.yaw / kDeg;
  // The far end of the track lands where the fixes say, within the noise's reach.
  const Eigen::Vector3d end(100.0, 60.0, 10.0);
  const Eigen::Vector3d truth
      = Eigen::AngleAxisd(0.7 * kDeg, Eigen::Vector3d::UnitZ()) * end + t;
  EXPECT_LT((fit.T_enu_map * end - truth).head<2>().norm(), 0.6);
}

TEST(MapAlignment, ExactPairsGiveTheExactMotionEvenForALargeTurn)
{
  // No noise (1 mm reported), 40 deg: the Procrustes start, then Gauss-Newton (A2).
  const Eigen::Vector3d t(-50.0, 20.0, 3.0);
  const auto fit = mp::fitMapAlignment(lTrack(40.0 * kDeg, t, 0.0), kFree);
  EXPECT_NEAR(fit.yaw, 40.0 * kDeg, 1e-9);
  EXPECT_LT((fit.T_enu_map.translation() - t).norm(), 1e-6);
}

TEST(MapAlignment, ATightHeadingPriorKeepsTheTurnNearZero)
{
  // The fixes say 0.7 deg, but the map frame's heading is known to 0.01 deg (an INS).
  const auto fit = mp::fitMapAlignment(lTrack(0.7 * kDeg, Eigen::Vector3d::Zero(), 1.5),
                                       0.01 * kDeg);
  EXPECT_LT(std::abs(fit.yaw), 0.03 * kDeg);
  EXPECT_LT(fit.yaw_sigma, 0.01 * kDeg);
}

TEST(MapAlignment, ZeroSigmaIsATranslationOnly)
{
  const Eigen::Vector3d t(3.0, -2.0, 0.5);
  const auto pairs = lTrack(0.0, t, 0.0);
  const auto fit = mp::fitMapAlignment(pairs, 0.0);
  EXPECT_EQ(fit.yaw, 0.0);
  EXPECT_TRUE(fit.T_enu_map.linear().isIdentity(0.0));
  EXPECT_LT((fit.T_enu_map.translation() - t).norm(), 1e-6);
}

TEST(MapAlignment, OnePlaceObservesNoTurn)
{
  // A platform standing still: every antenna at one place, the fixes scattered.
  std::vector<mp::AlignmentPair> pairs;
  for (int i = 0; i < 50; ++i) {
    mp::AlignmentPair p;
    p.antenna = Eigen::Vector3d(5.0, 5.0, 1.0);
    p.fix = p.antenna + Eigen::Vector3d(std::sin(i), std::cos(3 * i), 0.0);
    p.covariance = Eigen::Matrix3d::Identity();
    pairs.push_back(p);
  }
  const auto fit = mp::fitMapAlignment(pairs, kFree);
  EXPECT_EQ(fit.yaw, 0.0);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pairs)
    mean += p.fix / double(pairs.size());
  EXPECT_LT((fit.T_enu_map * pairs[0].antenna - mean).norm(), 1e-9);
}

TEST(MapAlignment, EachAxisIsWeighedByItsCovariance)
{
  // Heights known to 100 m (a ground truth without height) and 30 m off: the turn and
  // the horizontal shift are the horizontal pairs', the height follows the fixes'
  // mean without disturbing them.
  auto pairs = lTrack(0.5 * kDeg, Eigen::Vector3d(1.0, 1.0, 0.0), 0.0);
  for (auto& p : pairs) {
    p.fix.z() += 30.0;
    p.covariance = Eigen::Vector3d(1e-4, 1e-4, 1e4).asDiagonal();
  }
  const auto fit = mp::fitMapAlignment(pairs, kFree);
  EXPECT_NEAR(fit.yaw, 0.5 * kDeg, 1e-9);
  EXPECT_NEAR(fit.T_enu_map.translation().z(), 30.0, 1e-6);
}

TEST(MapAlignment, UnusablePairsAreSkippedAndNoneLeftIsIdentity)
{
  auto pairs = lTrack(0.5 * kDeg, Eigen::Vector3d::Zero(), 0.0);
  const std::size_t n = pairs.size();
  pairs[3].covariance = Eigen::Matrix3d::Zero();               // not positive-definite
  pairs[4].covariance(0, 1) = pairs[4].covariance(1, 0) = 1.0; // indefinite
  pairs[5].fix.x() = std::numeric_limits<double>::quiet_NaN(); // not finite
  pairs[6].antenna.y() = std::numeric_limits<double>::infinity();
  const auto fit = mp::fitMapAlignment(pairs, kFree);
  EXPECT_EQ(fit.pairs, n - 4);
  EXPECT_NEAR(fit.yaw, 0.5 * kDeg, 1e-9);

  std::vector<mp::AlignmentPair> bad(2);
  bad[0].covariance.setZero();
  bad[1].fix.setConstant(std::numeric_limits<double>::quiet_NaN());
  const auto none = mp::fitMapAlignment(bad, kFree);
  EXPECT_EQ(none.pairs, 0u);
  EXPECT_TRUE(none.T_enu_map.isApprox(Eigen::Isometry3d::Identity(), 0.0));
  EXPECT_TRUE(mp::fitMapAlignment({}, kFree).T_enu_map.matrix().isIdentity(0.0));
}
