#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/kitti_raw_dataset.h>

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

const fs::path kDrive0001
    = fs::path(PPI_SHARED_DATA_DIR) / "kitti_raw_2011_09_26_drive_0001_oxts";

// First record of KITTI raw 2011_09_26 drive 0001 (RTK integer, 11 satellites).
const char* kRecord
    = "49.015003823272 8.4342971002335 116.43032836914 0.035752 0.00903 "
      "-2.6087069803847 "
      "-6.811441479104 -11.275641809511 13.172716663769 -0.12475264293164 "
      "-0.032919903047354 -0.44519814607457 0.042957369847256 10.209865300506 "
      "-0.34030092211055 -0.31686915378551 10.209117821189 0.0090951755733632 "
      "-0.023140741253985 -0.017909034508194 0.0089018002187228 -0.022495299354602 "
      "-0.018809330937153 0.027658633371879 0.012727922061358 4 11 6 6 6";

fs::path
freshDir(const std::string& name)
{
  return ppi_test::freshTempDir("kitti", name);
}

/// A small synthetic drive: n OXTS records moving north 1 m per record, n scans.
fs::path
makeDrive(const std::string& name, int n, bool with_scans)
{
  const fs::path dir = freshDir(name);
  fs::create_directories(dir / "oxts" / "data");
  std::ofstream ts(dir / "oxts" / "timestamps.txt");
  for (int i = 0; i < n; ++i) {
    char file[32];
    std::snprintf(file, sizeof(file), "%010d.txt", i);
    std::string rec = kRecord;
    const std::string lat = std::to_string(49.0 + i * 1.0 / 111200.0);
    rec.replace(0, rec.find(' '), lat);
    std::ofstream(dir / "oxts" / "data" / file) << rec << "\n";
    char stamp[64];
    std::snprintf(stamp,
                  sizeof(stamp),
                  "2011-09-26 13:02:%02d.%09d",
                  25 + i / 10,
                  (i % 10) * 100000000);
    ts << stamp << "\n";
  }
  ts.close();
  std::ofstream(dir / "calib_imu_to_velo.txt")
      << "calib_time: 25-May-2012 16:47:16\nR: 1 0 0 0 1 0 0 0 1\nT: -0.8 0.3 -0.8\n";
  if (with_scans) {
    fs::create_directories(dir / "velodyne_points" / "data");
    for (int i = 0; i < n; ++i) {
      pcl::PointCloud<pcl::PointXYZI> c;
      for (int k = 0; k <= i; ++k) {
        pcl::PointXYZI p;
        p.x = k;
        p.y = i;
        p.z = 0.5f;
        p.intensity = 0.25f;
        c.push_back(p);
      }
      char file[32];
      std::snprintf(file, sizeof(file), "%010d.bin", i);
      saveKittiBin((dir / "velodyne_points" / "data" / file).string(), c);
    }
  }
  return dir;
}

} // namespace

TEST(KittiRawFormat, Timestamps)
{
  EXPECT_DOUBLE_EQ(parseKittiTimestamp("1970-01-01 00:00:00", "t"), 0.0);
  EXPECT_DOUBLE_EQ(parseKittiTimestamp("2000-03-01 00:00:01.5", "t"), 951868801.5);
  const double a = parseKittiTimestamp("2011-09-26 13:02:25.964389445", "t");
  const double b = parseKittiTimestamp("2011-09-26 13:02:26.074347616", "t");
  EXPECT_NEAR(b - a, 0.109958171, 1e-6);
  EXPECT_NEAR(a, 1317042145.964389445, 1e-6);
  const std::string e
      = errorOf([] { parseKittiTimestamp("2011-13-26 13:02:25", "f:3"); });
  EXPECT_NE(e.find("f:3: timestamp '2011-13-26 13:02:25' has a field out of range"),
            std::string::npos)
      << e;
  EXPECT_THROW(parseKittiTimestamp("2011-09-26T13:02:25", "x"), std::runtime_error);
  EXPECT_THROW(parseKittiTimestamp("2011-09-26 13:02:25.12x", "x"), std::runtime_error);
}

TEST(KittiRawFormat, OxtsLine)
{
  const OxtsRecord r = parseOxtsLine(kRecord, "rec");
  EXPECT_DOUBLE_EQ(r.lat, 49.015003823272);
  EXPECT_DOUBLE_EQ(r.yaw, -2.6087069803847);
  EXPECT_DOUBLE_EQ(r.pos_accuracy, 0.027658633371879);
  EXPECT_EQ(r.numsats, 11);
  EXPECT_EQ(r.posmode, 6);
  EnuConverter enu;
  const GnssFix f = oxtsToFix(r, 5.0, enu);
  EXPECT_EQ(f.status, GnssStatus::Fixed);
  EXPECT_NEAR(f.covariance(0, 0), r.pos_accuracy * r.pos_accuracy, 1e-15);
  EXPECT_NEAR(f.covariance(2, 2), 4 * r.pos_accuracy * r.pos_accuracy, 1e-15);
  const ImuSample s = oxtsToImu(r, 5.0);
  // The IMU x axis (vehicle front) points along the heading: yaw from east, CCW.
  const Eigen::Vector3d front = s.orientation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(front.y(), front.x()), r.yaw, 1e-3);
}

TEST(KittiRawFormat, BadOxtsLines)
{
  std::string missing = kRecord;
  missing = missing.substr(0, missing.rfind(' '));
  std::string e
      = errorOf([&] { parseOxtsLine(missing, "oxts/data/0000000007.txt:1"); });
  EXPECT_NE(e.find("oxts/data/0000000007.txt:1: expected 30 fields, found 29"),
            std::string::npos)
      << e;
  std::string lat = kRecord;
  lat.replace(0, lat.find(' '), "91.5");
  e = errorOf([&] { parseOxtsLine(lat, "r.txt:1"); });
  EXPECT_NE(e.find("r.txt:1: latitude 91.5 deg is outside [-90, 90]"),
            std::string::npos)
      << e;
  std::string word = kRecord;
  word.replace(word.find(' '), 1, " north ");
  e = errorOf([&] { parseOxtsLine(word, "r.txt:1"); });
  EXPECT_NE(e.find("r.txt:1: expected 30 fields, found 31"), std::string::npos) << e;
  std::string lon = kRecord;
  lon.replace(lon.find(' ') + 1, 15, "abc");
  e = errorOf([&] { parseOxtsLine(lon, "r.txt:1"); });
  EXPECT_NE(e.find("field 2 'abc' is not a finite number"), std::string::npos) << e;
}

TEST(KittiRaw, RealDrive0001Oxts)
{
  if (!fs::is_directory(kDrive0001))
    GTEST_SKIP() << "shared data not found at " << kDrive0001;
  const auto ds = KittiRawDataset::open(kDrive0001.string());
  EXPECT_EQ(ds->size(), 0u); // GNSS/IMU only: the folder has no velodyne scans
  ASSERT_EQ(ds->oxts().size(), 108u);
  ASSERT_EQ(ds->gnss().size(), 108u);
  ASSERT_EQ(ds->imu().size(), 108u);
  EXPECT_EQ(ds->info().kind, "KITTI raw");
  // 108 records at ~10 Hz with a few late ones: 11.04 s.
  EXPECT_NEAR(ds->info().last_stamp - ds->info().first_stamp, 11.04, 0.01);
  ASSERT_TRUE(ds->info().enu_origin_lat_lon_alt);
  EXPECT_NEAR(ds->info().enu_origin_lat_lon_alt->x(), 49.015003823272, 1e-12);
  EXPECT_TRUE(ds->gnss().front().position_enu.isZero(1e-9));
  double length = 0.0;
  for (std::size_t i = 1; i < ds->gnss().size(); ++i) {
    length += (ds->gnss()[i].position_enu - ds->gnss()[i - 1].position_enu).norm();
    EXPECT_GT(ds->gnss()[i].stamp, ds->gnss()[i - 1].stamp);
  }
  EXPECT_NEAR(length, 107.0, 3.0);
  for (const auto& f : ds->gnss()) {
    EXPECT_EQ(f.status, GnssStatus::Fixed); // posmode 6 (RTK integer) throughout
    EXPECT_LT(std::sqrt(f.covariance(0, 0)), 0.05);
  }
  // Calibration: T_velo_imu of the drive.
  EXPECT_NEAR(ds->info().extrinsics.T_scan_imu.translation().x(), -0.8086759, 1e-7);
  EXPECT_EQ(ds->info().extrinsics.gnss_lever_arm_scan,
            ds->info().extrinsics.T_scan_imu.translation());
  // Heading from the IMU agrees with the direction of travel (car drives forward).
  const Eigen::Vector3d d = ds->gnss()[20].position_enu - ds->gnss()[10].position_enu;
  const Eigen::Vector3d front = ds->imu()[15].orientation * Eigen::Vector3d::UnitX();
  EXPECT_GT(d.normalized().dot(front), 0.98);
  std::cout << ds->info().summary();
}

TEST(KittiRaw, SyntheticDriveWithScans)
{
  const fs::path dir = makeDrive("scans", 5, true);
  ASSERT_TRUE(KittiRawDataset::looksLike(dir.string()));
  const auto ds = KittiRawDataset::open(dir.string());
  ASSERT_EQ(ds->size(), 5u);
  const Frame f = ds->frame(3);
  EXPECT_EQ(f.scan->size(), 4u);
  EXPECT_EQ((*f.scan)[2].x, 2.f);
  EXPECT_EQ((*f.scan)[2].intensity, 0.25f);
  ASSERT_TRUE(f.gnss);
  EXPECT_NEAR(f.gnss->position_enu.y(), 3.0, 0.05); // 1 m north per record
  ASSERT_TRUE(f.imu);
  EXPECT_DOUBLE_EQ(f.stamp, ds->gnss()[3].stamp);
  EXPECT_THROW(ds->frame(5), std::out_of_range);
  fs::remove_all(dir);
}

TEST(KittiRaw, BadDrives)
{
  {
    const fs::path dir = makeDrive("bad_line", 4, false);
    std::ofstream(dir / "oxts" / "data" / "0000000002.txt") << "49.0 8.4 116\n";
    const std::string e = errorOf([&] { KittiRawDataset::open(dir.string()); });
    EXPECT_NE(e.find("0000000002.txt:1: expected 30 fields, found 3"),
              std::string::npos)
        << e;
    fs::remove_all(dir);
  }
  {
    const fs::path dir = makeDrive("bad_count", 4, false);
    std::ofstream(dir / "oxts" / "timestamps.txt", std::ios::app)
        << "2011-09-26 13:02:29.000000000\n";
    const std::string e = errorOf([&] { KittiRawDataset::open(dir.string()); });
    EXPECT_NE(e.find("timestamps.txt: 5 timestamps for 4 OXTS records"),
              std::string::npos)
        << e;
    fs::remove_all(dir);
  }
  {
    const fs::path dir = makeDrive("no_calib", 3, false);
    fs::remove(dir / "calib_imu_to_velo.txt");
    const std::string e = errorOf([&] { KittiRawDataset::open(dir.string()); });
    EXPECT_NE(e.find("calib_imu_to_velo.txt: missing"), std::string::npos) << e;
    fs::remove_all(dir);
  }
  {
    const fs::path dir = makeDrive("truncated_bin", 3, true);
    const fs::path bin = dir / "velodyne_points" / "data" / "0000000002.bin";
    fs::resize_file(bin, fs::file_size(bin) - 3);
    const auto ds = KittiRawDataset::open(dir.string());
    EXPECT_NO_THROW(ds->frame(1));
    const std::string e = errorOf([&] { ds->frame(2); });
    EXPECT_NE(e.find(bin.string() + ": size 45 bytes is not a multiple of 16"),
              std::string::npos)
        << e;
    fs::remove_all(dir);
  }
}
