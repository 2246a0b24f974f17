// Time synchronisation of GNSS and IMU streams to scan stamps.
#include <pcl_penalty_icp/io/frame_sync.h>

#include <gtest/gtest.h>

using namespace pcl_penalty_icp::io;

namespace {
std::vector<GnssFix>
track(double speed, double rate_hz, int n)
{
  std::vector<GnssFix> fixes;
  for (int i = 0; i < n; ++i) {
    GnssFix f;
    f.stamp = 100.0 + i / rate_hz;
    f.position_enu = Eigen::Vector3d(speed * (f.stamp - 100.0), 2.0, 0.5);
    f.covariance = Eigen::Vector3d(4e-4, 4e-4, 1.6e-3).asDiagonal();
    fixes.push_back(f);
  }
  return fixes;
}
} // namespace

TEST(FrameSync, InterpolatesGnssBetweenFixes)
{
  const auto fixes = track(5.0, 10.0, 20); // 5 m/s, 10 Hz: 0.5 m between fixes
  const auto f = interpolateFix(fixes, 100.537);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->position_enu.x(), 5.0 * 0.537, 1e-9);
  EXPECT_NEAR(f->stamp, 100.537, 1e-12);
  // The nearest fix (stamp 100.5) alone is 0.185 m off: 9 RTK sigmas.
  const auto n = nearestFix(fixes, 100.537);
  ASSERT_TRUE(n);
  EXPECT_NEAR(f->position_enu.x() - n->position_enu.x(), 0.185, 1e-9);
}

TEST(FrameSync, DropoutsAndNoFixGiveNone)
{
  auto fixes = track(1.0, 10.0, 30);
  fixes.erase(fixes.begin() + 10, fixes.begin() + 20); // 1 s dropout
  EXPECT_FALSE(interpolateFix(fixes, 101.45));
  EXPECT_TRUE(interpolateFix(fixes, 100.85));
  // Beyond the ends: only a fix within the extrapolation limit counts.
  EXPECT_FALSE(interpolateFix(fixes, 99.9));
  EXPECT_TRUE(interpolateFix(fixes, 99.99));
  // NoFix records are skipped; the worse status of the two is reported.
  auto g = track(1.0, 10.0, 5);
  g[2].status = GnssStatus::NoFix;
  g[3].status = GnssStatus::Float;
  const auto f = interpolateFix(g, 100.25);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->status, GnssStatus::Float);
  EXPECT_NEAR(f->position_enu.x(), 0.25, 1e-9);
  EXPECT_FALSE(interpolateFix({}, 1.0));
}

TEST(FrameSync, ImuSlerpAndMonotonic)
{
  std::vector<ImuSample> imu(2);
  imu[0].stamp = 1.0;
  imu[1].stamp = 1.1;
  imu[1].orientation
      = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  const auto s = interpolateImu(imu, 1.05);
  ASSERT_TRUE(s);
  EXPECT_NEAR(Eigen::AngleAxisd(s->orientation).angle(), 0.1, 1e-9);
  EXPECT_FALSE(interpolateImu(imu, 3.0));
  EXPECT_THROW(checkMonotonic({1.0, 2.0, 2.0}, "gnss.csv"), std::runtime_error);
  EXPECT_NO_THROW(checkMonotonic({1.0, 2.0, 3.0}, "gnss.csv"));
}
