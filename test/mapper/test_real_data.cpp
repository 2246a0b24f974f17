// Real data (../shared/data): the heading offset on KITTI OXTS, baseline mapping of
// 30 KITTI-360 scans.
#include "mapper_test_metrics.h"

#include <pcl_penalty_icp/io/kitti_raw_dataset.h>
#include <pcl_penalty_icp/io/open_dataset.h>
#include <pcl_penalty_icp/mapper/mapper.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace mp = pcl_penalty_icp::mapper;
namespace io = pcl_penalty_icp::io;

namespace {

TEST(HeadingOffset, RecoversOffsetInjectedIntoRealKittiOxts)
{
  const std::string dir
      = std::string(PPI_SHARED_DATA_DIR) + "/kitti_raw_2011_09_26_drive_0001_oxts";
  if (!fs::exists(dir))
    GTEST_SKIP() << dir << " not found";
  const auto ds = io::KittiRawDataset::open(dir);
  ASSERT_EQ(ds->gnss().size(), 108u);
  for (const double inject_deg : {-17.0, 12.0}) {
    std::vector<io::ImuSample> imu = ds->imu();
    const Eigen::Quaterniond off(
        Eigen::AngleAxisd(inject_deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
    for (auto& s : imu)
      s.orientation = off * s.orientation;
    mp::MapperConfig config;
    const auto est = mp::estimateHeadingOffset(ds->gnss(), imu, config.prior);
    ASSERT_TRUE(est.has_value());
    std::cout << "KITTI OXTS: injected " << inject_deg << " deg, estimated "
              << *est * 180 / M_PI << " deg\n";
    EXPECT_NEAR(*est * 180 / M_PI, inject_deg, 1.0);
  }
}

TEST(RealData, Kitti360BaselineWithConstantVelocityPrior)
{
  const std::string dir = std::string(PPI_SHARED_DATA_DIR) + "/kitti360_0000_3000-3029";
  if (!fs::exists(dir))
    GTEST_SKIP() << dir << " not found";
  const auto ds = io::openDataset(dir);
  ASSERT_EQ(ds->size(), 30u);
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Baseline;
  config.map.epsilon = 0.1;
  config.scan.min_range = 3.0;
  mp::Mapper mapper(config, ds->info().extrinsics);
  mp::MapperConfig stack_config = config;
  stack_config.mode = mp::MapperMode::Prior; // no GNSS/IMU: every scan at the prior
  mp::Mapper stacked(stack_config, ds->info().extrinsics);
  for (std::size_t i = 0; i < ds->size(); ++i) {
    const auto f = ds->frame(i);
    mapper.process(f);
    stacked.process(f);
  }
  EXPECT_EQ(mapper.fallbacks(), 0u);
  const auto& T = mapper.trajectory();
  for (std::size_t i = 1; i < T.size(); ++i) {
    const double d = (T[i - 1].pose.inverse() * T[i].pose).translation().norm();
    EXPECT_GE(d, 0.3) << "scan " << i;
    EXPECT_LE(d, 1.5) << "scan " << i;
  }
  const double crisp = ppi_test::meanPlaneThickness(mapper.mapPoints(), 0.5);
  const double blur = ppi_test::meanPlaneThickness(stacked.mapPoints(), 0.5);
  std::cout << "KITTI-360 plane thickness: mapped " << crisp << " m, stacked " << blur
            << " m\n";
  EXPECT_LT(crisp, 0.8 * blur);
}

} // namespace
