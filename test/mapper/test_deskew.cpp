// Motion compensation (deskew.h): D1 against the group law, a distorted simulated
// sweep moved back onto the true surfaces, the IMU rate, the frame's point times, and
// the azimuth timing of a real KITTI-360 scan.
#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/scan_folder_dataset.h>
#include <pcl_penalty_icp/mapper/deskew.h>
#include <pcl_penalty_icp/sim/lidar.h>
#include <pcl_penalty_icp/sim/world.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

using namespace pcl_penalty_icp;
namespace mp = pcl_penalty_icp::mapper;

namespace {

/// A car on an arc: 6 m/s forward, 30 deg/s of yaw, a little pitch rate.
mp::SweepMotion
arcMotion()
{
  mp::SweepMotion m;
  m.linear_velocity = Eigen::Vector3d(6.0, 0.0, 0.0);
  m.angular_velocity = Eigen::Vector3d(0.0, 0.05, 30.0 * M_PI / 180.0);
  m.rotation_source = m.translation_source = "test";
  return m;
}

/// The shared KITTI-360 scans (null when the data folder lacks them).
const std::string kKitti360 = std::string(PPI_SHARED_DATA_DIR)
                              + "/kitti360_0000_3000-3029/velodyne_points/data";

io::ScanFolderDataset::Ptr
kitti360()
{
  if (!std::filesystem::is_directory(kKitti360))
    return nullptr;
  return io::ScanFolderDataset::open(kKitti360);
}

/// Flat ground and a ring of buildings around the origin.
sim::World
townWorld()
{
  std::vector<sim::OrientedBox> boxes;
  for (int k = 0; k < 12; ++k) {
    const double a = 2.0 * M_PI * k / 12.0;
    sim::OrientedBox b;
    b.center = Eigen::Vector3d(18.0 * std::cos(a), 18.0 * std::sin(a), 3.0);
    b.half_extent = Eigen::Vector3d(2.0, 3.0, 3.0);
    b.yaw = a + 0.3;
    boxes.push_back(b);
  }
  return sim::World(sim::Terrain::flat(-60, -60, 1.0, 120, 120, 0.0), {}, {}, boxes);
}

/// Percentile q of the distances of the scan's points (scan frame, placed at T) to
/// the true surface.
double
surfacePercentile(const sim::World& world,
                  const pcl::PointCloud<pcl::PointXYZI>& scan,
                  const Eigen::Isometry3d& T,
                  double q)
{
  std::vector<double> d;
  for (const auto& p : scan)
    d.push_back(world.distanceToSurface(T * Eigen::Vector3d(p.x, p.y, p.z)));
  std::sort(d.begin(), d.end());
  return d.empty() ? NAN : d[static_cast<std::size_t>(q * (d.size() - 1))];
}

} // namespace

TEST(Deskew, SweepPoseIsTheExponentialOfTheTwist)
{
  const mp::SweepMotion m = arcMotion();
  const Eigen::Isometry3d a = mp::sweepPose(m, 0.03), b = mp::sweepPose(m, 0.05);
  // Exp((s + t) xi) = Exp(s xi) Exp(t xi) for a constant twist.
  EXPECT_TRUE((a * b).isApprox(mp::sweepPose(m, 0.08), 1e-12));
  EXPECT_TRUE(mp::sweepPose(m, 0.0).isApprox(Eigen::Isometry3d::Identity(), 1e-15));
  // The constant velocity of a registration pair gives the twist back.
  const mp::SweepMotion cv = mp::constantVelocityMotion(mp::sweepPose(m, 0.4), 0.4);
  EXPECT_LT((cv.linear_velocity - m.linear_velocity).norm(), 1e-9);
  EXPECT_LT((cv.angular_velocity - m.angular_velocity).norm(), 1e-9);
  EXPECT_EQ(cv.translation_source, "constant-velocity");
  EXPECT_TRUE(mp::constantVelocityMotion(a, 0.0).translation_source.empty());
}

// A sweep fired while the lidar moves on an arc,
// deskewed with the motion, lies on the true surfaces as the undistorted sweep does
// (range noise off, so both are exact up to float rounding: under 2 mm), while the raw
// distorted sweep is off by decimetres.
TEST(Deskew, DistortedSimulatedSweepLiesWithin2mmOfTheSurfacesAfterDeskew)
{
  const sim::World world = townWorld();
  sim::LidarConfig cfg;
  cfg.range_noise_m = 0.0;
  cfg.max_range_m = 50.0;
  const sim::Lidar lidar(cfg);
  Eigen::Isometry3d T0 = Eigen::Isometry3d::Identity();
  T0.translation() = Eigen::Vector3d(-3.0, 1.0, 1.8);
  const mp::SweepMotion m = arcMotion();
  const double stamp = 100.0;
  const sim::PoseAt pose = [&](double t) { return T0 * mp::sweepPose(m, t - stamp); };

  const sim::LidarScan undistorted = lidar.scan(world, pose, stamp, 7, false);
  const sim::LidarScan distorted = lidar.scan(world, pose, stamp, 7, true);
  ASSERT_EQ(distorted.point_time.size(), distorted.cloud.size());
  ASSERT_GT(distorted.cloud.size(), 10000u);

  const double p95_undistorted = surfacePercentile(world, undistorted.cloud, T0, 0.95);
  const double p95_raw = surfacePercentile(world, distorted.cloud, T0, 0.95);
  pcl::PointCloud<pcl::PointXYZI> deskewed = distorted.cloud;
  mp::deskewScan(deskewed, distorted.point_time, m);
  const double p95_deskewed = surfacePercentile(world, deskewed, T0, 0.95);
  const double max_deskewed = surfacePercentile(world, deskewed, T0, 1.0);
  std::cout << "surface distance p95: undistorted " << p95_undistorted << " m, raw "
            << p95_raw << " m, deskewed " << p95_deskewed << " m (max " << max_deskewed
            << " m)\n";
  EXPECT_LT(p95_undistorted, 2e-3);
  EXPECT_GT(p95_raw, 0.1); // 6 m/s over 0.1 s and 3 deg of yaw at 18 m
  EXPECT_LT(max_deskewed, 2e-3);

  // The same with the motion the mapper has: the constant velocity of two poses 0.4 s
  // apart (the IMU's rate is checked below).
  pcl::PointCloud<pcl::PointXYZI> cv = distorted.cloud;
  mp::deskewScan(
      cv, distorted.point_time, mp::constantVelocityMotion(mp::sweepPose(m, 0.4), 0.4));
  EXPECT_LT(surfacePercentile(world, cv, T0, 1.0), 2e-3);
  EXPECT_THROW(mp::deskewScan(cv, {0.0f}, m), std::invalid_argument);
}

// The IMU rate: the least-squares slope over 100 Hz samples with the simulator's white
// noise (0.3 deg on yaw, 0.15 on roll/pitch) is within 0.05 rad/s (about 4 sigma of
// the slope over 31 samples in 0.3 s) of the true rate, turned into the scan frame.
TEST(Deskew, ImuRateFromNoisySamples)
{
  const mp::SweepMotion m = arcMotion();
  Eigen::Matrix3d R_scan_imu
      = Eigen::AngleAxisd(27.0 * M_PI / 180.0, Eigen::Vector3d::UnitY())
            .toRotationMatrix();
  const Eigen::Quaterniond R_world_scan0(
      Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix());
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<io::ImuSample> imu;
  for (int k = -15; k <= 15; ++k) {
    const double t = 0.01 * k;
    // R_world_imu(t) = R_world_scan(t) R_scan_imu, R_world_scan(t) = R0 Exp(w t).
    const Eigen::Matrix3d R
        = R_world_scan0.toRotationMatrix() * mp::sweepPose(m, t).linear() * R_scan_imu;
    const Eigen::Vector3d noise(n(rng) * 0.15, n(rng) * 0.15, n(rng) * 0.3);
    io::ImuSample s;
    s.stamp = 50.0 + t;
    s.orientation = Eigen::Quaterniond(
        R * Eigen::AngleAxisd(noise.norm() * M_PI / 180.0, noise.normalized()));
    imu.push_back(s);
  }
  const auto w = mp::imuAngularVelocity(imu, 49.85, 50.15, R_scan_imu);
  ASSERT_TRUE(w.has_value());
  EXPECT_LT((*w - m.angular_velocity).norm(), 0.05) << w->transpose();
  // Too few samples, or samples covering too little of the window: none.
  EXPECT_FALSE(mp::imuAngularVelocity(imu, 49.99, 50.0, R_scan_imu).has_value());
  EXPECT_FALSE(mp::imuAngularVelocity(imu, 49.85, 51.0, R_scan_imu).has_value());
}

TEST(Deskew, ImuCubicFollowsVibrationThatAConstantRateMisses)
{
  // Roll and pitch vibrating at 4 Hz with 0.6 deg amplitude on top of a 30 deg/s turn,
  // sampled at 100 Hz with the simulator's AHRS white noise (0.15 deg roll/pitch,
  // 0.3 deg yaw): over a 0.1 s sweep D4's cubic errs by about the noise, less than
  // half the vibration, and the least-squares constant rate by more than twice that.
  const double amp = 0.6 * M_PI / 180.0, f = 4.0;
  const Eigen::Matrix3d R_scan_imu
      = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  auto R_world_scan = [&](double t) {
    return Eigen::Matrix3d(
        Eigen::AngleAxisd(0.5 + 30.0 * M_PI / 180.0 * t, Eigen::Vector3d::UnitZ())
        * Eigen::AngleAxisd(amp * std::sin(2 * M_PI * f * t + 0.3),
                            Eigen::Vector3d::UnitY())
        * Eigen::AngleAxisd(amp * std::cos(2 * M_PI * f * t),
                            Eigen::Vector3d::UnitX()));
  };
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<io::ImuSample> imu;
  const double stamp = 20.0;
  for (int k = -30; k <= 30; ++k) {
    const double t = 0.01 * k;
    const Eigen::Vector3d noise
        = Eigen::Vector3d(n(rng) * 0.15, n(rng) * 0.15, n(rng) * 0.3) * M_PI / 180.0;
    io::ImuSample s;
    s.stamp = stamp + t;
    s.orientation
        = Eigen::Quaterniond(R_world_scan(t) * R_scan_imu
                             * Eigen::AngleAxisd(noise.norm(), noise.normalized()));
    imu.push_back(s);
  }
  // The sweep: t in [0, 0.1] s, the window widened by half of it on either side, as
  // the mapper does (a narrower one follows faster vibration, but the cubic's noise at
  // the window's edge, where the stamp lies, then turns the whole scan).
  const auto fit = mp::imuRotationFit(imu, stamp, -0.05, 0.15, R_scan_imu);
  ASSERT_TRUE(fit.has_value());
  const auto rate = mp::imuAngularVelocity(imu, stamp - 0.05, stamp + 0.15, R_scan_imu);
  ASSERT_TRUE(rate.has_value());
  mp::SweepMotion cubic, constant;
  cubic.imu_rotation = fit;
  cubic.angular_velocity = constant.angular_velocity = *rate;
  double worst_cubic = 0.0, worst_rate = 0.0;
  for (double t = 0.0; t <= 0.1001; t += 0.01) {
    const Eigen::Matrix3d truth = R_world_scan(0.0).transpose() * R_world_scan(t);
    auto err = [&](const mp::SweepMotion& m) {
      return Eigen::AngleAxisd(truth.transpose() * mp::sweepPose(m, t).linear())
          .angle();
    };
    worst_cubic = std::max(worst_cubic, err(cubic));
    worst_rate = std::max(worst_rate, err(constant));
  }
  EXPECT_LT(worst_cubic, 0.5 * amp) << worst_cubic * 180 / M_PI << " deg";
  EXPECT_GT(worst_rate, 2.0 * worst_cubic)
      << worst_rate * 180 / M_PI << " deg vs " << worst_cubic * 180 / M_PI;
  // Too few samples for a cubic: none (imuAngularVelocity's rate is used instead).
  EXPECT_FALSE(mp::imuRotationFit(imu, stamp, 0.0, 0.05, R_scan_imu).has_value());
}

TEST(Deskew, FramePointTimesPreferTheTimeField)
{
  io::Frame f;
  f.scan.reset(new pcl::PointCloud<pcl::PointXYZI>);
  pcl::PointXYZI p;
  p.x = 0.0f;
  p.y = 5.0f; // azimuth +90 deg
  p.z = 0.0f;
  f.scan->push_back(p);
  std::string source;
  EXPECT_TRUE(mp::framePointTimes(f, source).empty()); // no field, timing unknown
  EXPECT_TRUE(source.empty());
  f.sweep = io::SweepTiming::kitti(); // counter-clockwise from behind, stamp mid-sweep
  auto t = mp::framePointTimes(f, source);
  EXPECT_EQ(source, "azimuth");
  ASSERT_EQ(t.size(), 1u);
  // Counter-clockwise, the left (+90 deg) comes a quarter sweep after forward.
  EXPECT_NEAR(t[0], 0.025, 1e-6);
  f.sweep.clockwise = true; // ... clockwise a quarter sweep before
  EXPECT_NEAR(mp::framePointTimes(f, source)[0], -0.025, 1e-6);
  f.sweep.stamp = io::SweepTiming::Stamp::End; // a quarter into a sweep ending at 0
  EXPECT_NEAR(mp::framePointTimes(f, source)[0], 0.025 - 0.1, 1e-6);
  f.point_time = {0.07f};
  EXPECT_EQ(mp::framePointTimes(f, source), std::vector<float>{0.07f});
  EXPECT_EQ(source, "point-time");
  f.point_time = {1.5e9f}; // absolute stamps are not offsets within a sweep
  EXPECT_TRUE(mp::framePointTimes(f, source).empty());
  EXPECT_NE(source.find("beyond 1 s"), std::string::npos);
}

// A real KITTI-360 sweep (HDL-64E), read through the scan-folder reader with its
// declared KITTI timing: the .bin stores the 64 rings one after the other, each in
// firing order, so the azimuth times must increase monotonically along each ring and
// drop back only at a ring's end. A wrong spin direction makes them decrease; a wrong
// start azimuth puts a drop inside every ring.
TEST(Deskew, AzimuthTimesOfKitti360IncreaseOverEachRing)
{
  const auto ds = kitti360();
  if (!ds)
    GTEST_SKIP() << kKitti360 << " not found";
  EXPECT_EQ(ds->info().sweep.stamp, io::SweepTiming::Stamp::Middle);
  const io::Frame f = ds->frame(0);
  std::string source;
  const std::vector<float> t = mp::framePointTimes(f, source);
  EXPECT_EQ(source, "azimuth");
  ASSERT_EQ(t.size(), f.scan->size());
  ASSERT_GT(t.size(), 100000u);
  std::size_t drops = 0, decreases = 0, run = 0, longest_run = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const float d = t[i] - t[i - 1];
    if (d < -0.05f) {
      ++drops; // a new ring starts behind the car
      longest_run = std::max(longest_run, run);
      run = 0;
    } else if (d < 0.0f) {
      ++decreases;
    } else {
      ++run;
    }
  }
  longest_run = std::max(longest_run, run);
  const auto [lo, hi] = std::minmax_element(t.begin(), t.end());
  std::cout << t.size() << " points, " << drops << " ring ends, " << decreases
            << " decreases, times " << *lo << " .. " << *hi << " s\n";
  EXPECT_EQ(decreases, 0u);
  EXPECT_GE(drops, 60u); // 64 lasers
  EXPECT_LE(drops, 70u);
  EXPECT_GT(longest_run, 1500u); // a full ring at 0.18 deg
  EXPECT_GE(*lo, -0.05f);
  EXPECT_LE(*hi, 0.05f);
}

// The KITTI-360 sweep's times and its deskew are the same bits with one thread and
// with several (the poses are tabled before the parallel loop; no shared state).
TEST(Deskew, ThreadCountDoesNotChangeTimesOrPoints)
{
  const auto ds = kitti360();
  if (!ds)
    GTEST_SKIP() << kKitti360 << " not found";
  const io::Frame f = ds->frame(0);
  Parallelism serial, threads;
  serial.threads = 1;
  threads.threads = 3; // more than this machine's cores: uneven chunks
  threads.min_points_for_threads_search = 1;
  std::string source;
  const std::vector<float> t1 = mp::framePointTimes(f, source, serial);
  const std::vector<float> t3 = mp::framePointTimes(f, source, threads);
  ASSERT_GT(t1.size(), 100000u);
  EXPECT_TRUE(t1 == t3);
  const mp::SweepMotion m = arcMotion();
  pcl::PointCloud<pcl::PointXYZI> a = *f.scan, b = *f.scan;
  mp::deskewScan(a, t1, m, serial);
  mp::deskewScan(b, t1, m, threads);
  std::size_t differ = 0, moved = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    differ += !(a[i].getVector3fMap() == b[i].getVector3fMap());
    moved += !(a[i].getVector3fMap() == (*f.scan)[i].getVector3fMap());
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(moved, a.size() / 2); // the deskew did move the points
}

// deskewScan interpolates D1 between short time bins: on the real KITTI-360 sweep
// (a time per point, up to 80 m) turning at 1 rad/s about a tilted axis and driving at
// 20 m/s, every point lies within 1e-5 m of its exact D2 (float coordinates there
// resolve 4e-6 m). A time that is not finite still gives a non-finite point (the first
// one too), and one time for all points gives that time's pose.
TEST(Deskew, InterpolatedPosesMatchTheExactDeskew)
{
  const auto ds = kitti360();
  if (!ds)
    GTEST_SKIP() << kKitti360 << " not found";
  const io::Frame f = ds->frame(0);
  std::string source;
  std::vector<float> t = mp::framePointTimes(f, source);
  ASSERT_GT(t.size(), 100000u);
  mp::SweepMotion m;
  m.linear_velocity = Eigen::Vector3d(20.0, 0.5, 0.2);
  m.angular_velocity = Eigen::Vector3d(0.3, 0.2, 0.9).normalized();
  t[0] = t[17] = std::numeric_limits<float>::quiet_NaN();
  pcl::PointCloud<pcl::PointXYZI> a = *f.scan;
  mp::deskewScan(a, t, m);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (i == 0 || i == 17)
      continue;
    const Eigen::Vector3d p = (*f.scan)[i].getVector3fMap().cast<double>();
    const Eigen::Vector3d want = mp::sweepPose(m, t[i]) * p;
    worst = std::max(worst, (a[i].getVector3fMap().cast<double>() - want).norm());
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_FALSE(a[0].getVector3fMap().allFinite());
  EXPECT_FALSE(a[17].getVector3fMap().allFinite());
  // One time for every point (a sweep stamped at once): D2 with that time's pose.
  pcl::PointCloud<pcl::PointXYZI> b = *f.scan;
  mp::deskewScan(b, std::vector<float>(b.size(), 0.03f), m);
  const Eigen::Isometry3d T = mp::sweepPose(m, 0.03f);
  for (std::size_t i = 0; i < b.size(); i += 97)
    EXPECT_LT((b[i].getVector3fMap().cast<double>()
               - T * (*f.scan)[i].getVector3fMap().cast<double>())
                  .norm(),
              1e-5);
}
