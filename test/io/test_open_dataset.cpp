#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/native_dataset_writer.h>
#include <pcl_penalty_icp/io/open_dataset.h>

#include "io_test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp::io;

namespace {

using ppi_test::errorOf;

const fs::path kData(PPI_SHARED_DATA_DIR);

fs::path
freshDir(const std::string& name)
{
  return ppi_test::freshTempDir("open", name);
}

pcl::PointCloud<pcl::PointXYZI>
tinyCloud()
{
  pcl::PointCloud<pcl::PointXYZI> c;
  c.push_back(pcl::PointXYZI(1.f));
  return c;
}

} // namespace

TEST(OpenDataset, PicksTheNativeReader)
{
  const fs::path dir = freshDir("native");
  {
    NativeDatasetWriter w(dir.string());
    w.addScan(1.0, tinyCloud());
    w.addScan(1.1, tinyCloud());
    w.finish(NativeDatasetContent{});
  }
  const auto ds = openDataset(dir.string());
  EXPECT_EQ(ds->info().kind, "pcl_penalty_icp dataset");
  EXPECT_EQ(ds->size(), 2u);
  const std::string s = ds->info().summary();
  EXPECT_NE(s.find("scans:     2"), std::string::npos) << s;
  fs::remove_all(dir);
}

TEST(OpenDataset, PicksScanFolders)
{
  const fs::path dir = freshDir("folder");
  fs::create_directories(dir / "velodyne_points" / "data");
  saveKittiBin((dir / "velodyne_points" / "data" / "0.bin").string(), tinyCloud());
  saveKittiBin((dir / "velodyne_points" / "data" / "1.bin").string(), tinyCloud());
  auto ds = openDataset(dir.string()); // the drive folder: velodyne_points/data
  EXPECT_EQ(ds->info().kind, "scan folder (KITTI .bin)");
  EXPECT_EQ(ds->size(), 2u);
  ds = openDataset((dir / "velodyne_points" / "data").string());
  EXPECT_EQ(ds->size(), 2u);
  fs::remove_all(dir);
}

TEST(OpenDataset, PicksRealData)
{
  const fs::path kitti = kData / "kitti_raw_2011_09_26_drive_0001_oxts";
  const fs::path k360 = kData / "kitti360_0000_3000-3029";
  if (!fs::is_directory(kitti) || !fs::is_directory(k360))
    GTEST_SKIP() << "shared data not found at " << kData;
  auto ds = openDataset(kitti.string());
  EXPECT_EQ(ds->info().kind, "KITTI raw");
  EXPECT_EQ(ds->gnss().size(), 108u);
  ds = openDataset(k360.string());
  EXPECT_EQ(ds->info().kind, "scan folder (KITTI .bin)");
  EXPECT_EQ(ds->size(), 30u);
}

TEST(OpenDataset, ClearErrors)
{
  const fs::path dir = freshDir("errors");
  std::string e = errorOf([&] { openDataset((dir / "nothing").string()); });
  EXPECT_NE(e.find("nothing: does not exist"), std::string::npos) << e;

  e = errorOf([&] { openDataset(dir.string()); });
  EXPECT_NE(e.find(dir.string() + ": empty folder"), std::string::npos) << e;

  std::ofstream(dir / "notes.txt") << "hello\n";
  fs::create_directories(dir / "images");
  e = errorOf([&] { openDataset(dir.string()); });
  EXPECT_NE(e.find(dir.string() + ": unknown layout (found "), std::string::npos) << e;
  EXPECT_NE(e.find("images/"), std::string::npos) << e;

  e = errorOf([&] { openDataset((dir / "notes.txt").string()); });
  EXPECT_NE(e.find("notes.txt: a file that is not a ROS 1 bag"), std::string::npos)
      << e;
  std::ofstream(dir / "fake.bag") << "#ROSBAG V1.2\n";
  e = errorOf([&] { openDataset((dir / "fake.bag").string()); });
  EXPECT_NE(e.find("fake.bag: not a ROS 1 bag"), std::string::npos) << e;

  const fs::path unfinished = dir / "unfinished";
  {
    NativeDatasetWriter w(unfinished.string());
    w.addScan(1.0, tinyCloud());
  }
  e = errorOf([&] { openDataset(unfinished.string()); });
  EXPECT_NE(e.find("unfinished pcl_penalty_icp dataset"), std::string::npos) << e;
  fs::remove_all(dir);
}
