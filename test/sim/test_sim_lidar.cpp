// RS-16 lidar on analytic scenes: beam geometry, exact ranges without noise, the
// tilted mount, range noise and determinism across thread counts.
#include <pcl_penalty_icp/sim/lidar.h>
#include <pcl_penalty_icp/sim/platform.h>

#include <gtest/gtest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <cmath>
#include <cstring>

using namespace pcl_penalty_icp;
using namespace pcl_penalty_icp::sim;

namespace {

Eigen::Isometry3d
at(const Eigen::Vector3d& t)
{
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = t;
  return T;
}

bool
sameCloud(const LidarScan& a, const LidarScan& b)
{
  return a.cloud.size() == b.cloud.size() && a.point_time == b.point_time
         && std::memcmp(a.cloud.points.data(),
                        b.cloud.points.data(),
                        a.cloud.size() * sizeof(pcl::PointXYZI))
                == 0;
}

} // namespace

TEST(SimLidar, Rs16Geometry)
{
  const Lidar lidar;
  EXPECT_EQ(lidar.numRays(), 28800u);
  EXPECT_EQ(lidar.numColumns(), 1800);
  EXPECT_NEAR(std::asin(lidar.direction(0, 0).z()) * 180 / M_PI, -15.0, 1e-9);
  EXPECT_NEAR(std::asin(lidar.direction(15, 0).z()) * 180 / M_PI, 15.0, 1e-9);
  EXPECT_NEAR(lidar.direction(7, 0).y(), 0.0, 1e-12);
  // Clockwise: column 450 looks at -y.
  EXPECT_NEAR(
      lidar.direction(7, 450).normalized().y(), -std::cos(1 * M_PI / 180), 1e-9);
  EXPECT_NEAR(lidar.columnTime(900), 0.05, 1e-12);
}

TEST(SimLidar, FlatGroundRangesAreExactWithoutNoise)
{
  LidarConfig cfg;
  cfg.range_noise_m = 0.0;
  cfg.max_range_m = 40.0;
  const Lidar lidar(cfg);
  const World world(Terrain::flat(-100, -100, 1.0, 200, 200, 0.0), {}, {}, {});
  const double h = 1.5;
  const LidarScan scan = lidar.scan(
      world,
      [&](double) {
        return at({0.3, -0.2, h});
      },
      0.0,
      7);
  // Beams below the horizon whose ground range is within 40 m: -15..-3 deg (7 beams).
  EXPECT_EQ(scan.cloud.size(), 7u * 1800u);
  for (const auto& p : scan.cloud.points) {
    EXPECT_NEAR(p.z, -h, 1e-4); // float storage
    const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    EXPECT_NEAR(r, h / std::sin(-std::asin(p.z / r)), 1e-4);
    EXPECT_GE(r, cfg.min_range_m);
    EXPECT_LE(r, cfg.max_range_m);
  }
  EXPECT_TRUE(scan.point_time.empty());
}

TEST(SimLidar, TiltedMountSeesTheGroundAhead)
{
  LidarConfig cfg;
  cfg.range_noise_m = 0.0;
  const Lidar lidar(cfg);
  PlatformConfig platform;
  const World world(Terrain::flat(-200, -200, 1.0, 400, 400, 0.0), {}, {}, {});
  const Eigen::Isometry3d T = at({0, 0, 0.25}) * platform.T_body_lidar();
  const LidarScan scan = lidar.scan(
      world, [&](double) { return T; }, 0.0, 1);
  // With a 27 deg tilt every beam reaches the ground in front (azimuth 0 column).
  int ahead = 0;
  for (const auto& p : scan.cloud.points) {
    const Eigen::Vector3d q = T * Eigen::Vector3d(p.x, p.y, p.z);
    EXPECT_NEAR(q.z(), 0.0, 1e-4);
    ahead += q.x() > 0.0;
  }
  EXPECT_GT(ahead, static_cast<int>(scan.cloud.size() * 0.6));
  EXPECT_GT(scan.cloud.size(), 14000u);
}

TEST(SimLidar, RangeNoiseAndDeterminismAcrossThreads)
{
  const Lidar lidar; // 2.5 cm noise
  std::vector<Capsule> caps;
  for (int k = 0; k < 50; ++k) {
    Capsule c;
    c.a = Eigen::Vector3d(5 + k * 0.3, -3, 1 + 0.02 * k);
    c.b = Eigen::Vector3d(5 + k * 0.3, 3, 1.5);
    c.radius = 0.05;
    caps.push_back(c);
  }
  const World world(Terrain::flat(-60, -60, 1.0, 120, 120, 0.0), {}, caps, {});
  const PoseAt pose = [](double t) {
    Eigen::Isometry3d T = at({t * 5.0, 0.0, 1.2});
    T.linear()
        = Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return T;
  };
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  const LidarScan a = lidar.scan(world, pose, 0.0, 42, true, 0.01);
#ifdef _OPENMP
  omp_set_num_threads(2);
#endif
  const LidarScan b = lidar.scan(world, pose, 0.0, 42, true, 0.01);
  EXPECT_TRUE(sameCloud(a, b));
  const LidarScan c = lidar.scan(world, pose, 0.0, 43, true, 0.01);
  EXPECT_FALSE(sameCloud(a, c));
  ASSERT_EQ(a.point_time.size(), a.cloud.size());
  for (float t : a.point_time) {
    EXPECT_GE(t, 0.0f);
    EXPECT_LT(t, 0.1f);
  }
  // Snow: ~1 % of the rays return from a flake within 12 m.
  EXPECT_GT(a.num_snow, 150u);
  EXPECT_LT(a.num_snow, 450u);

  // Range noise on the ground: residual of z (pose at t, flat ground) ~ 2.5 cm * sin.
  const LidarScan s = lidar.scan(
      world,
      [](double) {
        return at({-30, 0, 1.2});
      },
      0.0,
      9);
  double sum2 = 0.0;
  int n = 0;
  for (const auto& p : s.cloud.points) {
    const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    if (p.z > -0.5 || p.x > 0.0)
      continue;                           // ground points behind (no capsules there)
    const double true_r = 1.2 * r / -p.z; // the ray's exact ground range
    sum2 += (r - true_r) * (r - true_r);
    ++n;
  }
  ASSERT_GT(n, 1000);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.025, 0.003);
}
