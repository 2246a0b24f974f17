// Lidar on analytic scenes, determinism across thread counts; GNSS consistency
// (NEES ~ 3) and canopy degradation; IMU offset and noise.
#include <pcl_penalty_icp/sim/gnss_model.h>
#include <pcl_penalty_icp/sim/imu_model.h>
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

namespace {

// Straight walk at 1 m/s through alternating 200 m open / 200 m dense stretches.
std::vector<GnssSample>
runGnss(const GnssConfig& cfg, double duration, std::uint64_t seed)
{
  GnssModel model(cfg, seed);
  return model.simulate(
      0.0,
      duration,
      [](double t) { return Eigen::Vector3d(t, 0.3 * t, 2.0); },
      [](const Eigen::Vector3d& p) {
        const double phase = std::fmod(p.x(), 400.0);
        return phase < 200.0 ? 0.05 : 0.3 + 0.5 * std::fmod(p.x(), 200.0) / 200.0;
      });
}

double
nees(const GnssSample& s)
{
  const Eigen::Vector3d e = s.fix.position_enu - s.true_position;
  return e.dot(s.fix.covariance.inverse() * e);
}

} // namespace

TEST(SimGnss, ReportedCovarianceIsConsistentWithTheAppliedErrors)
{
  GnssConfig cfg;
  const auto samples = runGnss(cfg, 8000.0, 11);
  double sum = 0.0, sum_fixed = 0.0, sum_deg = 0.0;
  int n = 0, n_fixed = 0, n_deg = 0, outliers = 0, nofix = 0;
  for (const auto& s : samples) {
    if (s.fix.status == io::GnssStatus::NoFix) {
      ++nofix;
      continue;
    }
    if (s.outlier) {
      ++outliers;
      EXPECT_GT((s.fix.position_enu - s.true_position).norm(), 1.0);
      continue;
    }
    const double v = nees(s);
    sum += v;
    ++n;
    if (s.fix.status == io::GnssStatus::Fixed) {
      sum_fixed += v;
      ++n_fixed;
    } else {
      sum_deg += v;
      ++n_deg;
    }
  }
  ASSERT_GT(n, 30000);
  EXPECT_NEAR(sum / n, 3.0, 0.25);
  EXPECT_NEAR(sum_fixed / n_fixed, 3.0, 0.35);
  EXPECT_NEAR(sum_deg / n_deg, 3.0, 0.35);
  EXPECT_GT(outliers, 20);
  EXPECT_GT(nofix, 5);
  // Silent dropouts leave gaps longer than one period.
  int gaps = 0;
  for (std::size_t k = 1; k < samples.size(); ++k)
    gaps += samples[k].fix.stamp - samples[k - 1].fix.stamp > 0.3;
  EXPECT_GT(gaps, 2);
}

TEST(SimGnss, CanopyDegradesTheSolution)
{
  const auto samples = runGnss(GnssConfig(), 2000.0, 3);
  double open_sigma = 0.0, dense_sigma = 0.0;
  int n_open = 0, n_dense = 0, fixed_open = 0, fixed_dense = 0;
  for (const auto& s : samples) {
    if (s.fix.status == io::GnssStatus::NoFix)
      continue;
    const double phase = std::fmod(s.true_position.x(), 400.0);
    // Geometric mean of the ellipse axes (the ellipse has an aspect ratio).
    const double sigma_h
        = std::pow(s.fix.covariance.topLeftCorner<2, 2>().determinant(), 0.25);
    if (phase > 20.0 && phase < 200.0) { // open, after re-fixing
      open_sigma += sigma_h;
      ++n_open;
      fixed_open += s.fix.status == io::GnssStatus::Fixed;
    } else if (phase > 250.0) {
      dense_sigma += sigma_h;
      ++n_dense;
      fixed_dense += s.fix.status == io::GnssStatus::Fixed;
    }
  }
  EXPECT_GT(fixed_open, 0.95 * n_open);
  EXPECT_EQ(fixed_dense, 0);
  EXPECT_NEAR(open_sigma / n_open, 0.02, 1e-9);
  EXPECT_GT(dense_sigma / n_dense, 0.5);
}

TEST(SimGnss, OptimisticReportUnderstatesTheErrors)
{
  GnssConfig cfg;
  cfg.optimistic = true;
  const auto samples = runGnss(cfg, 2000.0, 5);
  double sum = 0.0;
  int n = 0;
  for (const auto& s : samples)
    if (s.fix.status != io::GnssStatus::NoFix && !s.outlier) {
      sum += nees(s);
      ++n;
      EXPECT_TRUE(s.applied_covariance.isApprox(s.fix.covariance * 6.25));
    }
  EXPECT_GT(sum / n, 12.0);
}

TEST(SimImu, MagnetometerOffsetAndUnbiasedRollPitch)
{
  ImuConfig cfg;
  cfg.yaw_offset_deg = 18.0;
  const ImuModel imu(cfg, 4);
  const auto stamps = imu.stamps(0.0, 600.0);
  ASSERT_EQ(stamps.size(), 60001u);
  const auto truth = [](double t) {
    return Eigen::Matrix3d(
        (Eigen::AngleAxisd(0.01 * t, Eigen::Vector3d::UnitZ())
         * Eigen::AngleAxisd(0.05 * std::sin(t), Eigen::Vector3d::UnitY())
         * Eigen::AngleAxisd(0.04 * std::cos(0.7 * t), Eigen::Vector3d::UnitX()))
            .toRotationMatrix());
  };
  const auto samples = imu.simulate(stamps, truth);
  double yaw_sum = 0.0, r_sum = 0.0, r2 = 0.0, p_sum = 0.0, p2 = 0.0, wander_max = 0.0;
  for (const auto& s : samples) {
    const Eigen::Matrix3d R = s.orientation.toRotationMatrix();
    const Eigen::Matrix3d T = truth(s.stamp);
    const double roll = std::atan2(R(2, 1), R(2, 2)) - std::atan2(T(2, 1), T(2, 2));
    const double pitch = std::asin(-R(2, 0)) - std::asin(-T(2, 0));
    const double yaw = std::remainder(
        std::atan2(R(1, 0), R(0, 0)) - std::atan2(T(1, 0), T(0, 0)), 2 * M_PI);
    yaw_sum += yaw;
    r_sum += roll;
    r2 += roll * roll;
    p_sum += pitch;
    p2 += pitch * pitch;
    wander_max
        = std::max(wander_max, std::abs(imu.yawErrorAt(s.stamp) - 18.0 * M_PI / 180));
  }
  const double n = static_cast<double>(samples.size());
  const double deg = M_PI / 180.0;
  EXPECT_NEAR(yaw_sum / n, 18.0 * deg, 1.5 * deg);
  EXPECT_NEAR(r_sum / n, 0.0, 0.01 * deg);
  EXPECT_NEAR(p_sum / n, 0.0, 0.01 * deg);
  EXPECT_NEAR(std::sqrt(r2 / n), 0.15 * deg, 0.01 * deg);
  EXPECT_NEAR(std::sqrt(p2 / n), 0.15 * deg, 0.01 * deg);
  EXPECT_GT(wander_max, 0.3 * deg);
  EXPECT_LE(wander_max, 1.5 * deg + 1e-12);
}
