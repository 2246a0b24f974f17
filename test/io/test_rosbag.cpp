#include <pcl_penalty_icp/io/enu.h>
#include <pcl_penalty_icp/io/rosbag_dataset.h>

#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>

#include "io_test_util.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp::io;

namespace {

using ppi_test::errorOf;

fs::path
freshDir(const std::string& name)
{
  return ppi_test::freshTempDir("bag", name);
}

const double kT0 = 1600000000.0;
const Eigen::Vector3d kOrigin(46.78, -71.27, 80.0);

sensor_msgs::PointField
field(const std::string& name, std::uint32_t offset, std::uint8_t type)
{
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

/// Scan i: 10 + i points, x = k, y = i, z = 0.5, intensity = k / 10, t = k * 1e-3 s.
sensor_msgs::PointCloud2
makeCloud(int i)
{
  sensor_msgs::PointCloud2 m;
  m.header.stamp = ros::Time(kT0 + 0.1 * i);
  m.header.frame_id = "lidar";
  m.height = 1;
  m.width = 10 + i;
  using PF = sensor_msgs::PointField;
  m.fields = {field("x", 0, PF::FLOAT32),
              field("y", 4, PF::FLOAT32),
              field("z", 8, PF::FLOAT32),
              field("intensity", 12, PF::FLOAT32),
              field("t", 16, PF::UINT32)};
  m.point_step = 20;
  m.row_step = m.point_step * m.width;
  m.is_dense = true;
  m.data.resize(m.row_step);
  for (std::uint32_t k = 0; k < m.width; ++k) {
    const float v[4] = {float(k), float(i), 0.5f, k / 10.f};
    const std::uint32_t t_ns = k * 1000000u;
    std::memcpy(&m.data[k * 20], v, 16);
    std::memcpy(&m.data[k * 20 + 16], &t_ns, 4);
  }
  return m;
}

Eigen::Vector3d
fixLla(int k)
{
  return kOrigin + Eigen::Vector3d(1e-5 * k, 2e-5 * k, 0.1 * k);
}

/// 5 scans at 10 Hz, 10 fixes at 20 Hz (fix 3 has no fix), 50 IMU samples at 100 Hz.
void
writeBag(const std::string& path, bool second_cloud_topic = false)
{
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (int i = 0; i < 5; ++i) {
    // Written slightly after the header stamp, as a driver would.
    bag.write("/points", ros::Time(kT0 + 0.1 * i + 0.02), makeCloud(i));
    if (second_cloud_topic)
      bag.write("/points_raw", ros::Time(kT0 + 0.1 * i + 0.02), makeCloud(i));
  }
  for (int k = 0; k < 10; ++k) {
    sensor_msgs::NavSatFix m;
    m.header.stamp = ros::Time(kT0 + 0.05 * k);
    m.status.status = k == 3 ? sensor_msgs::NavSatStatus::STATUS_NO_FIX
                             : sensor_msgs::NavSatStatus::STATUS_GBAS_FIX;
    const Eigen::Vector3d lla = fixLla(k);
    m.latitude = lla.x();
    m.longitude = lla.y();
    m.altitude = lla.z();
    m.position_covariance = {4e-4, 1e-5, 0, 1e-5, 4e-4, 0, 0, 0, 1.6e-3};
    m.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
    bag.write("/fix", ros::Time(kT0 + 0.05 * k + 0.01), m);
  }
  for (int k = 0; k < 50; ++k) {
    sensor_msgs::Imu m;
    m.header.stamp = ros::Time(kT0 + 0.01 * k);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.01 * k, Eigen::Vector3d::UnitZ()));
    m.orientation.w = q.w();
    m.orientation.x = q.x();
    m.orientation.y = q.y();
    m.orientation.z = q.z();
    m.orientation_covariance = {1e-6, 0, 0, 0, 1e-6, 0, 0, 0, 1e-4};
    bag.write("/imu/data", ros::Time(kT0 + 0.01 * k), m);
  }
  bag.close();
}

} // namespace

TEST(Rosbag, RoundTrip)
{
  ASSERT_TRUE(RosbagDataset::available());
  const fs::path dir = freshDir("rt");
  const std::string path = (dir / "drive.bag").string();
  writeBag(path);
  EXPECT_TRUE(RosbagDataset::looksLike(path));
  RosbagOptions o;
  o.points_topic = "/points";
  o.gnss_topic = "/fix";
  o.imu_topic = "/imu/data";
  const auto ds = RosbagDataset::open(path, o);
  EXPECT_EQ(ds->info().kind, "ROS bag");
  ASSERT_EQ(ds->size(), 5u);
  ASSERT_EQ(ds->gnss().size(), 10u);
  ASSERT_EQ(ds->imu().size(), 50u);
  EXPECT_NEAR(ds->info().first_stamp, kT0, 1e-6);
  EXPECT_NEAR(ds->info().last_stamp, kT0 + 0.4, 1e-6);
  ASSERT_TRUE(ds->info().enu_origin_lat_lon_alt);
  EXPECT_TRUE(ds->info().enu_origin_lat_lon_alt->isApprox(kOrigin, 1e-12));

  EnuConverter enu(kOrigin);
  for (int k = 0; k < 10; ++k) {
    const GnssFix& f = ds->gnss()[k];
    EXPECT_NEAR(f.stamp, kT0 + 0.05 * k, 1e-6);
    if (k == 3) {
      EXPECT_EQ(f.status, GnssStatus::NoFix);
      continue;
    }
    EXPECT_EQ(f.status, GnssStatus::Fixed); // GBAS with a 2 cm sigma
    EXPECT_TRUE(f.position_enu.isApprox(enu.toEnu(fixLla(k)), 1e-9));
    EXPECT_NEAR(f.covariance(0, 0), 4e-4, 1e-9);
    EXPECT_NEAR(f.covariance(2, 2), 1.6e-3, 1e-9);
  }
  for (int k = 0; k < 50; ++k) {
    const ImuSample& s = ds->imu()[k];
    EXPECT_NEAR(Eigen::AngleAxisd(s.orientation).angle(), 0.01 * k, 1e-9);
    EXPECT_NEAR(s.rpy_stddev.z(), 0.01, 1e-12);
  }
  // Frames read back the same points, in any order of access.
  for (int i : {4, 0, 2, 1, 3}) {
    const Frame f = ds->frame(i);
    const auto expected = makeCloud(i);
    EXPECT_NEAR(f.stamp, kT0 + 0.1 * i, 1e-6);
    ASSERT_EQ(f.scan->size(), expected.width);
    ASSERT_EQ(f.point_time.size(), expected.width);
    for (std::uint32_t k = 0; k < expected.width; ++k) {
      EXPECT_EQ((*f.scan)[k].x, float(k));
      EXPECT_EQ((*f.scan)[k].y, float(i));
      EXPECT_EQ((*f.scan)[k].intensity, k / 10.f);
      EXPECT_NEAR(f.point_time[k], k * 1e-3, 1e-9);
    }
    ASSERT_TRUE(f.gnss);
    EXPECT_NEAR(f.gnss->stamp, f.stamp, 1e-6); // fixes at 20 Hz line up with scans
    ASSERT_TRUE(f.imu);
    EXPECT_NEAR(Eigen::AngleAxisd(f.imu->orientation).angle(), 0.1 * i, 1e-6);
  }
  EXPECT_THROW(ds->frame(5), std::out_of_range);
  fs::remove_all(dir);
}

TEST(Rosbag, TopicsChosenAutomaticallyWhenUnique)
{
  const fs::path dir = freshDir("auto");
  const std::string path = (dir / "a.bag").string();
  writeBag(path);
  const auto ds = RosbagDataset::open(path);
  EXPECT_EQ(ds->topics().points_topic, "/points");
  EXPECT_EQ(ds->topics().gnss_topic, "/fix");
  EXPECT_EQ(ds->topics().imu_topic, "/imu/data");
  EXPECT_EQ(ds->size(), 5u);
  fs::remove_all(dir);
}

TEST(Rosbag, BadBags)
{
  const fs::path dir = freshDir("bad");
  const std::string path = (dir / "b.bag").string();
  writeBag(path, true);
  RosbagOptions o;
  o.points_topic = "/velodyne_points";
  std::string e = errorOf([&] { RosbagDataset::open(path, o); });
  EXPECT_NE(e.find(path + ": no topic '/velodyne_points'"), std::string::npos) << e;
  EXPECT_NE(e.find("/points [sensor_msgs/PointCloud2]"), std::string::npos) << e;

  o.points_topic = "/fix";
  e = errorOf([&] { RosbagDataset::open(path, o); });
  EXPECT_NE(e.find("topic '/fix' is sensor_msgs/NavSatFix, expected "
                   "sensor_msgs/PointCloud2"),
            std::string::npos)
      << e;

  e = errorOf([&] { RosbagDataset::open(path); }); // two PointCloud2 topics
  EXPECT_NE(e.find("several sensor_msgs/PointCloud2 topics"), std::string::npos) << e;

  // A truncated bag.
  const std::string cut = (dir / "cut.bag").string();
  fs::copy_file(path, cut);
  fs::resize_file(cut, fs::file_size(cut) / 3);
  e = errorOf([&] { RosbagDataset::open(cut); });
  EXPECT_NE(e.find(cut + ": "), std::string::npos) << e;

  // Not a bag at all.
  const std::string txt = (dir / "x.bag").string();
  std::ofstream(txt) << "hello\n";
  EXPECT_FALSE(RosbagDataset::looksLike(txt));
  e = errorOf([&] { RosbagDataset::open(txt); });
  EXPECT_NE(e.find(txt + ": cannot open ROS bag"), std::string::npos) << e;
  fs::remove_all(dir);
}

namespace {

std::string
readAll(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A bag with one /points message whose 40 data bytes are all 0xAB.
std::string
markedBag(const fs::path& dir)
{
  const std::string path = (dir / "m.bag").string();
  sensor_msgs::PointCloud2 m = makeCloud(0);
  m.width = 2;
  m.row_step = 40;
  m.data.assign(40, 0xAB);
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.write("/points", ros::Time(kT0), m);
  bag.close();
  return path;
}

} // namespace

TEST(Rosbag, LyingLengthInsideAMessageIsRefusedBeforeAllocating)
{
  const fs::path dir = freshDir("lying");
  const std::string path = markedBag(dir);
  std::string bytes = readAll(path);
  const std::string marked = std::string("\x28\0\0\0", 4) + std::string(40, '\xAB');
  const auto at = bytes.find(marked);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, 4, std::string("\xF0\xFF\xFF\x7F", 4)); // 2 GB of data, it says
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  const std::string e = errorOf([&] { RosbagDataset::open(path); });
  EXPECT_NE(e.find(path
                   + " topic /points message 0: sensor_msgs/PointCloud2: data needs "
                     "2147483632 bytes"),
            std::string::npos)
      << e;
  fs::remove_all(dir);
}

TEST(Rosbag, UnknownMessageDefinitionIsRefusedNotDereferenced)
{
  const fs::path dir = freshDir("md5");
  const std::string path = markedBag(dir);
  std::string bytes = readAll(path);
  const std::string md5
      = ros::message_traits::MD5Sum<sensor_msgs::PointCloud2>::value();
  std::size_t n = 0;
  for (auto at = bytes.find(md5); at != std::string::npos;
       at = bytes.find(md5, at), ++n)
    bytes.replace(at, md5.size(), std::string(md5.size(), 'f'));
  ASSERT_GT(n, 0u);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  const std::string e = errorOf([&] { RosbagDataset::open(path); });
  EXPECT_NE(e.find(path
                   + " topic /points message 0: a sensor_msgs/PointCloud2 with MD5 "
                     "sum ffff"),
            std::string::npos)
      << e;
  fs::remove_all(dir);
}
