// The scan filter before registration and insertion.
#include <pcl_penalty_icp/mapper/scan_filter.h>

#include <gtest/gtest.h>

#include <limits>

namespace mp = pcl_penalty_icp::mapper;

namespace {

// The scan filter (PCL: removeNaNFromPointCloud, ConditionalRemoval on the range,
// VoxelGrid): non-finite points counted and dropped, the range crop inclusive at both
// ends, the voxel copy one point per occupied voxel.
TEST(ScanFilter, DropsNonFiniteAndCropsTheRange)
{
  mp::MapperConfig config;
  config.scan.min_range = 1.5;
  config.scan.max_range = 100.0;
  config.scan.voxel_leaf = 0.5;
  auto scan = pcl::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  auto add = [&](float x, float y, float z) {
    pcl::PointXYZI p;
    p.x = x, p.y = y, p.z = z, p.intensity = 1.f;
    scan->push_back(p);
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  add(nan, 0, 0);
  add(0, inf, 0);
  add(0.5f, 0, 0);  // too close
  add(1.5f, 0, 0);  // on the near bound: kept
  add(0, 0, 100.f); // on the far bound: kept
  add(150.f, 0, 0); // too far
  for (int i = 0; i < 10; ++i)
    add(10.f + 0.01f * i, 5.f, 0.f); // one voxel
  add(20.f, 5.f, 0.f);
  const mp::FilteredScan f = mp::filterScan(scan, config.scan, config.icp);
  EXPECT_EQ(f.raw_points, scan->size());
  EXPECT_EQ(f.non_finite, 2u);
  ASSERT_EQ(f.full->size(), 13u);
  for (const auto& p : *f.full) {
    const float r = p.getVector3fMap().norm();
    EXPECT_GE(r, 1.5f);
    EXPECT_LE(r, 100.f);
  }
  EXPECT_EQ(f.voxel->size(), 4u);
  // Null, empty and all-NaN scans give empty clouds, not an error.
  EXPECT_TRUE(mp::filterScan(nullptr, config.scan, config.icp).full->empty());
  auto nans = pcl::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  nans->resize(5);
  for (auto& p : *nans)
    p.x = p.y = p.z = nan;
  const mp::FilteredScan g = mp::filterScan(nans, config.scan, config.icp);
  EXPECT_EQ(g.non_finite, 5u);
  EXPECT_TRUE(g.full->empty() && g.voxel->empty());
}

} // namespace
