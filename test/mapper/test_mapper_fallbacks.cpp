// Mapper on synthetic scans: bad input and divergence fall back as documented.
#include "box_scan.h"

#include <pcl_penalty_icp/mapper/mapper.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace mp = pcl_penalty_icp::mapper;
namespace io = pcl_penalty_icp::io;

namespace {

TEST(Mapper, BadInputGivesDocumentedFallbacks)
{
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Penalty;
  mp::Mapper mapper(config, io::Extrinsics());
  io::Frame f;
  f.stamp = 10.0;
  f.scan = ppi_test::boxScan(Eigen::Isometry3d::Identity()); // no GNSS, no IMU
  auto r = mapper.process(f);
  EXPECT_FALSE(r.fallback);
  const std::size_t size0 = mapper.mapSize();
  EXPECT_GT(size0, 1000u);

  // Empty and null scans: prior pose, nothing inserted.
  f.stamp = 10.1;
  f.scan = pcl::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  r = mapper.process(f);
  EXPECT_TRUE(r.fallback);
  EXPECT_NE(r.fallback_reason.find("usable points"), std::string::npos);
  f.stamp = 10.2;
  f.scan.reset();
  r = mapper.process(f);
  EXPECT_TRUE(r.fallback);
  EXPECT_EQ(mapper.mapSize(), size0);

  // All-NaN scan.
  f.stamp = 10.3;
  f.scan = ppi_test::boxScan(Eigen::Isometry3d::Identity());
  for (auto& p : *f.scan)
    p.x = NAN;
  r = mapper.process(f);
  EXPECT_TRUE(r.fallback);
  EXPECT_NE(r.fallback_reason.find("non-finite"), std::string::npos);

  // Some NaN points, a GNSS fix without a position, no IMU: registers fine.
  f.stamp = 10.4;
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation() = Eigen::Vector3d(0.3, 0.1, 0);
  f.scan = ppi_test::boxScan(moved);
  for (std::size_t i = 0; i < f.scan->size(); i += 10)
    (*f.scan)[i].z = NAN;
  io::GnssFix nofix;
  nofix.stamp = 10.4;
  nofix.status = io::GnssStatus::NoFix;
  f.gnss = nofix;
  r = mapper.process(f);
  EXPECT_FALSE(r.fallback) << r.fallback_reason;
  EXPECT_EQ(r.penalties, 0u); // no fix, no penalty
  EXPECT_NEAR(
      (mapper.trajectory().back().pose.translation() - moved.translation()).norm(),
      0.0,
      0.05);

  // Out-of-order stamp: skipped, no pose added.
  const std::size_t poses = mapper.trajectory().size();
  f.stamp = 10.0;
  r = mapper.process(f);
  EXPECT_TRUE(r.skipped);
  EXPECT_NE(r.fallback_reason.find("not after"), std::string::npos);
  EXPECT_EQ(mapper.trajectory().size(), poses);

  // The map is still valid: finite points, epsilon apart.
  const auto map = mapper.mapPoints();
  for (const auto& p : *map)
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  EXPECT_EQ(mapper.skipped(), 1u);
  EXPECT_EQ(mapper.fallbacks(), 3u);
}

TEST(Mapper, DivergenceFallsBackAndDoesNotCorruptTheMap)
{
  mp::MapperConfig config;
  config.mode = mp::MapperMode::PenaltyGnss;
  io::Extrinsics ex;
  mp::Mapper mapper(config, ex);
  io::Frame f;
  f.stamp = 1.0;
  f.scan = ppi_test::boxScan(Eigen::Isometry3d::Identity());
  io::GnssFix fix;
  fix.stamp = 1.0;
  fix.covariance = Eigen::Matrix3d::Identity() * 1e-4;
  f.gnss = fix;
  mapper.process(f);
  const std::size_t size0 = mapper.mapSize();
  // A confident fix 20 m away from where the scan fits (a multipath jump): the gate
  // drops it, so no penalty and no GNSS increment; the scan registers in place and
  // adds almost nothing to the map.
  f.stamp = 1.1;
  fix.stamp = 1.1;
  fix.position_enu = Eigen::Vector3d(20, 0, 0);
  f.gnss = fix;
  const auto r = mapper.process(f);
  EXPECT_EQ(r.penalties, 0u);
  EXPECT_LT(mapper.trajectory().back().pose.translation().norm(), 0.1);
  EXPECT_LE(mapper.mapSize(), size0 + size0 / 100);
}

// A lidar outage longer than r_max: when scans return, the map near the sensor is
// empty. The first scan back starts the map there at the prior's pose (GNSS), and the
// next ones register against it, instead of every later scan falling back on an
// empty cut map and the map ending at the outage.
class OutageLongerThanRmax : public ::testing::TestWithParam<mp::MapIndex>
{
};

TEST_P(OutageLongerThanRmax, TheMapGoesOnWhereTheScansReturn)
{
  mp::MapperConfig config;
  config.mode = mp::MapperMode::PenaltyGnss;
  config.map_index.type = GetParam();
  mp::Mapper mapper(config, io::Extrinsics());
  const Eigen::Vector3d room_b(300.0, 0.0, 0.0); // a second room, 300 m east
  const double speed = 5.0, dt = 0.5;            // m/s, s between scans
  io::Frame f;
  std::size_t outage_end = 0, first_back = 0;
  for (std::size_t i = 0;; ++i) {
    const double x = speed * dt * double(i);
    if (x > room_b.x() + 10.0)
      break;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(x, 0, 0);
    f.index = i;
    f.stamp = 100.0 + dt * double(i);
    io::GnssFix fix;
    fix.stamp = f.stamp;
    fix.position_enu = T.translation();
    fix.covariance = Eigen::Matrix3d::Identity() * 1e-4;
    f.gnss = fix;
    if (x <= 5.0) // room A, around the origin
      f.scan = ppi_test::boxScan(T);
    else if (x < room_b.x() - 10.0) { // the outage: no returns
      f.scan = pcl::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
      outage_end = i;
    } else { // room B, the box moved to room_b
      Eigen::Isometry3d T_b = T;
      T_b.translation() -= room_b;
      f.scan = ppi_test::boxScan(T_b);
      if (first_back == 0)
        first_back = i;
    }
    const std::size_t map_before = mapper.mapSize();
    const auto r = mapper.process(f);
    if (i == first_back && first_back > 0) {
      EXPECT_TRUE(r.fallback);
      EXPECT_TRUE(r.starts_map) << r.fallback_reason;
      EXPECT_NE(r.fallback_reason.find("starts the map"), std::string::npos);
      EXPECT_GT(mapper.mapSize(), map_before + 1000);
    } else if (first_back > 0) {
      EXPECT_FALSE(r.fallback) << "scan " << i << ": " << r.fallback_reason;
      EXPECT_FALSE(r.starts_map);
    }
    // Every pose within 10 cm of the truth, through the outage and after it.
    EXPECT_LT((mapper.trajectory().back().pose.translation() - T.translation()).norm(),
              0.1)
        << "scan " << i;
  }
  ASSERT_GT(outage_end, 100u);
  ASSERT_GT(first_back, outage_end);
  // Room B is in the map, at its place: map points near its far wall (x = 320 m).
  std::size_t near_wall = 0;
  const auto map_points = mapper.mapPoints(); // a new cloud: keep it alive for the loop
  for (const auto& p : *map_points)
    near_wall += std::abs(p.x - float(room_b.x() + 20.0)) < 0.1f;
  EXPECT_GT(near_wall, 500u);
}

INSTANTIATE_TEST_SUITE_P(BothIndexes,
                         OutageLongerThanRmax,
                         ::testing::Values(mp::MapIndex::Incremental,
                                           mp::MapIndex::Rebuild),
                         [](const auto& info) {
                           return info.param == mp::MapIndex::Incremental
                                      ? std::string("Incremental")
                                      : std::string("Rebuild");
                         });

} // namespace
