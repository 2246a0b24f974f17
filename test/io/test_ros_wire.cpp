// Checked deserialization of sensor_msgs wire bytes: what roscpp serializes comes back
// unchanged; a cut at any byte, a byte too many or a lying length is refused naming
// the message.
#include "ros_wire.h"

#include <ros/serialization.h>

#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>

using namespace pcl_penalty_icp::io;

namespace {

template <typename T>
std::vector<std::uint8_t>
wire(const T& msg)
{
  std::vector<std::uint8_t> b(ros::serialization::serializationLength(msg));
  ros::serialization::OStream out(b.data(), static_cast<std::uint32_t>(b.size()));
  ros::serialization::serialize(out, msg);
  return b;
}

sensor_msgs::PointCloud2
cloud()
{
  sensor_msgs::PointCloud2 m;
  m.header.frame_id = "velodyne";
  m.header.stamp = ros::Time(1600000000, 5);
  m.height = 1;
  m.width = 3;
  for (const char* n : {"x", "y", "z"}) {
    sensor_msgs::PointField f;
    f.name = n;
    f.offset = static_cast<std::uint32_t>(4 * m.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    m.fields.push_back(f);
  }
  m.point_step = 12;
  m.row_step = 36;
  m.data.resize(36);
  for (std::size_t i = 0; i < 36; ++i)
    m.data[i] = static_cast<std::uint8_t>(i);
  m.is_dense = true;
  return m;
}

/// Every cut of the wire bytes and one extra byte are refused, naming `where`.
template <typename T>
void
expectEveryCutRefused(const std::vector<std::uint8_t>& b)
{
  for (std::size_t n = 0; n < b.size(); ++n) {
    try {
      detail::deserializeChecked<T>(b.data(), n, "x.bag topic /t message 3");
      ADD_FAILURE() << "a cut at " << n << " of " << b.size() << " bytes was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("x.bag topic /t message 3: ", 0), 0u)
          << e.what();
    }
  }
  auto more = b;
  more.push_back(0);
  EXPECT_THROW(detail::deserializeChecked<T>(more.data(), more.size(), "x"),
               std::runtime_error);
}

} // namespace

TEST(RosWire, PointCloud2RoundTripsAndCutsAreRefused)
{
  const auto m = cloud();
  const auto b = wire(m);
  const auto back
      = detail::deserializeChecked<sensor_msgs::PointCloud2>(b.data(), b.size(), "x");
  EXPECT_EQ(back.header.frame_id, "velodyne");
  EXPECT_EQ(back.header.stamp, m.header.stamp);
  ASSERT_EQ(back.fields.size(), 3u);
  EXPECT_EQ(back.fields[2].name, "z");
  EXPECT_EQ(back.fields[2].offset, 8u);
  EXPECT_EQ(back.data, m.data);
  EXPECT_EQ(back.row_step, 36u);
  EXPECT_TRUE(back.is_dense);
  expectEveryCutRefused<sensor_msgs::PointCloud2>(b);
}

TEST(RosWire, LyingLengthsAreRefused)
{
  auto b = wire(cloud());
  // The data length sits 41 bytes before the end (u32 length, 36 bytes, is_dense).
  const std::uint32_t lie = 0xFFFFFFF0u;
  std::memcpy(b.data() + b.size() - 41, &lie, 4);
  try {
    detail::deserializeChecked<sensor_msgs::PointCloud2>(b.data(), b.size(), "x.bag");
    FAIL() << "a 4 GB data length was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("data needs 4294967280 bytes"),
              std::string::npos)
        << e.what();
  }
  // A field count of 2^32 - 1 in a message of ~100 bytes.
  auto f = wire(cloud());
  const std::size_t fields_at = 12 + 4 + 8 + 8; // header (seq, stamp, "velodyne"), h, w
  std::memcpy(f.data() + fields_at, &lie, 4);
  EXPECT_THROW(
      detail::deserializeChecked<sensor_msgs::PointCloud2>(f.data(), f.size(), "x"),
      std::runtime_error);
}

TEST(RosWire, NavSatFixAndImuRoundTripAndCutsAreRefused)
{
  sensor_msgs::NavSatFix fix;
  fix.header.frame_id = "gps";
  fix.latitude = 46.5;
  fix.longitude = -71.25;
  fix.altitude = 80.0;
  fix.position_covariance[8] = 0.25;
  fix.status.status = 2;
  const auto fb = wire(fix);
  const auto fix2
      = detail::deserializeChecked<sensor_msgs::NavSatFix>(fb.data(), fb.size(), "x");
  EXPECT_EQ(fix2.latitude, 46.5);
  EXPECT_EQ(fix2.position_covariance[8], 0.25);
  EXPECT_EQ(fix2.status.status, 2);
  expectEveryCutRefused<sensor_msgs::NavSatFix>(fb);

  sensor_msgs::Imu imu;
  imu.header.frame_id = "imu";
  imu.orientation.z = 0.6;
  imu.orientation.w = 0.8;
  imu.linear_acceleration_covariance[4] = 3.0;
  const auto ib = wire(imu);
  const auto imu2
      = detail::deserializeChecked<sensor_msgs::Imu>(ib.data(), ib.size(), "x");
  EXPECT_EQ(imu2.orientation.w, 0.8);
  EXPECT_EQ(imu2.linear_acceleration_covariance[4], 3.0);
  expectEveryCutRefused<sensor_msgs::Imu>(ib);
}
