// The sensor_msgs conversions: every size product in 64 bits, fields inside a point,
// absurd coordinates refused, errors naming the bag topic.
#include "ros_conversions.h"

#include <gtest/gtest.h>

#include <cstring>

using namespace pcl_penalty_icp::io;

namespace {

sensor_msgs::PointCloud2
cloudXyz(std::uint32_t width, std::uint32_t height, std::uint32_t step)
{
  sensor_msgs::PointCloud2 c;
  c.width = width;
  c.height = height;
  c.point_step = step;
  c.row_step = width * step;
  for (std::uint32_t k = 0; k < 3; ++k) {
    sensor_msgs::PointField f;
    f.name = std::string(1, static_cast<char>('x' + k));
    f.offset = 4 * k;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.data.assign(std::size_t{c.row_step} * height, 0);
  return c;
}

std::string
convertError(const sensor_msgs::PointCloud2& c)
{
  pcl::PointCloud<pcl::PointXYZI> scan;
  std::vector<float> t;
  try {
    detail::pointCloud2ToScan(c, "drive.bag:/points #3", scan, t);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "<no exception>";
}

} // namespace

TEST(RosConversions, SizeProductsDoNotWrap)
{
  // width * point_step = 2^32 wraps to 0 in 32 bits.
  auto c = cloudXyz(1, 1, 16);
  c.width = 65536;
  c.point_step = 65536;
  c.row_step = 0;
  c.data.clear();
  EXPECT_NE(convertError(c).find("drive.bag:/points #3: PointCloud2 row_step 0 is "
                                 "less than width 65536 x point_step 65536"),
            std::string::npos)
      << convertError(c);
  c.point_step = 65535;
  c.row_step = 0xffffffffu;
  EXPECT_NE(convertError(c).find("does not hold 65536 points"), std::string::npos);
  auto rows = cloudXyz(4, 3, 12);
  rows.data.resize(rows.data.size() - 1);
  EXPECT_NE(convertError(rows).find("data size 143 does not hold 12 points"),
            std::string::npos);
}

TEST(RosConversions, FieldsMustLieInsideAPoint)
{
  auto c = cloudXyz(2, 1, 12);
  c.fields[2].offset = 10;
  EXPECT_NE(convertError(c).find("field 'z' has an unknown type or lies outside"),
            std::string::npos);
  c.fields[2].offset = 0xfffffffcu;
  EXPECT_NE(convertError(c).find("lies outside"), std::string::npos);
}

TEST(RosConversions, AbsurdCoordinatesAreRefused)
{
  auto c = cloudXyz(2, 1, 12);
  const float big = 1e30f;
  std::memcpy(c.data.data() + 12, &big, 4);
  EXPECT_NE(convertError(c).find("point 1 has a coordinate"), std::string::npos)
      << convertError(c);
  auto ok = cloudXyz(3, 2, 12);
  pcl::PointCloud<pcl::PointXYZI> scan;
  std::vector<float> t;
  detail::pointCloud2ToScan(ok, "b", scan, t);
  EXPECT_EQ(scan.size(), 6u);
}
