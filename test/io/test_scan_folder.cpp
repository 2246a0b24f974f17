#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/scan_folder_dataset.h>

#include "io_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp::io;

namespace {

using ppi_test::errorOf;

const fs::path kKitti360 = fs::path(PPI_SHARED_DATA_DIR) / "kitti360_0000_3000-3029"
                           / "velodyne_points" / "data";

fs::path
freshDir(const std::string& name)
{
  return ppi_test::freshTempDir("folder", name);
}

pcl::PointCloud<pcl::PointXYZI>
cloudOf(int n)
{
  pcl::PointCloud<pcl::PointXYZI> c;
  for (int i = 0; i < n; ++i) {
    pcl::PointXYZI p;
    p.x = i;
    p.y = 1;
    p.z = 2;
    p.intensity = 0.5f;
    c.push_back(p);
  }
  return c;
}

} // namespace

TEST(ScanFolder, RealKitti360Scans)
{
  if (!fs::is_directory(kKitti360))
    GTEST_SKIP() << "shared data not found at " << kKitti360;
  ASSERT_TRUE(ScanFolderDataset::looksLike(kKitti360.string()));
  const auto ds = ScanFolderDataset::open(kKitti360.string());
  ASSERT_EQ(ds->size(), 30u);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kKitti360))
    files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 30u);
  EXPECT_EQ(files.front().filename(), "0000003000.bin");
  EXPECT_TRUE(ds->stampSource().empty());
  EXPECT_TRUE(ds->gnss().empty());
  EXPECT_TRUE(ds->imu().empty());
  EXPECT_DOUBLE_EQ(ds->info().last_stamp, 2.9);
  for (std::size_t i = 0; i < ds->size(); ++i) {
    const Frame f = ds->frame(i);
    EXPECT_EQ(f.index, i);
    EXPECT_DOUBLE_EQ(f.stamp, 0.1 * i);
    // The data README says 112k-124k points (rounded: the smallest scan has 111 883).
    EXPECT_GE(f.scan->size(), 111500u) << i;
    EXPECT_LE(f.scan->size(), 124000u) << i;
    EXPECT_EQ(f.scan->size() * 16, fs::file_size(files[i])) << files[i];
    EXPECT_FALSE(f.gnss);
    EXPECT_FALSE(f.imu);
    // HDL-64E: ranges within ~120 m, reflectance in [0, 1].
    const auto& p = (*f.scan)[f.scan->size() / 2];
    EXPECT_LT(p.getVector3fMap().norm(), 130.f);
    EXPECT_GE(p.intensity, 0.f);
    EXPECT_LE(p.intensity, 1.f);
  }
}

TEST(ScanFolder, PcdFolderWithTimestamps)
{
  const fs::path dir = freshDir("pcd");
  for (int i = 0; i < 3; ++i)
    saveScanPcd((dir / ("scan_" + std::to_string(i) + ".pcd")).string(),
                cloudOf(i + 1));
  std::ofstream(dir / "timestamps.txt") << "10.0\n10.05\n10.1\n";
  const auto ds = ScanFolderDataset::open(dir.string());
  ASSERT_EQ(ds->size(), 3u);
  EXPECT_EQ(ds->stampSource(), (dir / "timestamps.txt").string());
  EXPECT_EQ(ds->info().kind, "scan folder (PCD)");
  EXPECT_DOUBLE_EQ(ds->frame(1).stamp, 10.05);
  EXPECT_EQ(ds->frame(2).scan->size(), 3u);

  std::ofstream(dir / "timestamps.txt") << "10.0\n10.05\n";
  const std::string e = errorOf([&] { ScanFolderDataset::open(dir.string()); });
  EXPECT_NE(e.find("timestamps.txt: 2 timestamps for 3 scans"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(ScanFolder, KittiLayoutTimestampsInParent)
{
  const fs::path root = freshDir("velo");
  const fs::path data = root / "data";
  fs::create_directories(data);
  for (int i = 0; i < 2; ++i)
    saveKittiBin((data / ("000000000" + std::to_string(i) + ".bin")).string(),
                 cloudOf(4));
  std::ofstream(root / "timestamps.txt") << "2011-09-26 13:02:25.964389445\n"
                                            "2011-09-26 13:02:26.074347616\n";
  const auto ds = ScanFolderDataset::open(data.string());
  EXPECT_EQ(ds->info().kind, "scan folder (KITTI .bin)");
  EXPECT_NEAR(ds->frame(1).stamp - ds->frame(0).stamp, 0.10996, 1e-5);
  fs::remove_all(root);
}

TEST(ScanFolder, BadFolders)
{
  const fs::path dir = freshDir("bad");
  EXPECT_FALSE(ScanFolderDataset::looksLike(dir.string()));
  std::string e = errorOf([&] { ScanFolderDataset::open(dir.string()); });
  EXPECT_NE(e.find(dir.string() + ": no scans"), std::string::npos) << e;

  saveKittiBin((dir / "a.bin").string(), cloudOf(3));
  saveScanPcd((dir / "b.pcd").string(), cloudOf(3));
  e = errorOf([&] { ScanFolderDataset::open(dir.string()); });
  EXPECT_NE(e.find("holds both .bin and .pcd"), std::string::npos) << e;
  fs::remove(dir / "b.pcd");

  // Truncated .bin: the error names the file and the size problem.
  std::ofstream(dir / "b.bin", std::ios::binary) << std::string(40, '\0');
  const auto ds = ScanFolderDataset::open(dir.string());
  e = errorOf([&] { ds->frame(1); });
  EXPECT_NE(
      e.find((dir / "b.bin").string() + ": size 40 bytes is not a multiple of 16"),
      std::string::npos)
      << e;
  fs::remove_all(dir);
}
