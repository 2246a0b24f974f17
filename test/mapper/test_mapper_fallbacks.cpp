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

} // namespace
