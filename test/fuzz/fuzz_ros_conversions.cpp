// Fuzzes the sensor_msgs conversions: the input's first bytes are the PointCloud2's
// layout (width, height, point_step, row_step, up to 6 fields), the rest its data;
// the same bytes also fill a NavSatFix and an Imu.
#include <pcl_penalty_icp/io/enu.h>

#include "ros_conversions.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace {

/// Reads values off the front of the input, zeros once it runs out.
struct Bytes
{
  const std::uint8_t* p;
  std::size_t n;

  template <typename T>
  T
  take()
  {
    T v{};
    const std::size_t k = std::min(sizeof(T), n);
    std::memcpy(&v, p, k);
    p += k;
    n -= k;
    return v;
  }
};

} // namespace

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace pcl_penalty_icp::io;
  Bytes in{data, size};
  sensor_msgs::PointCloud2 cloud;
  cloud.width = in.take<std::uint32_t>();
  cloud.height = in.take<std::uint32_t>();
  cloud.point_step = in.take<std::uint32_t>();
  cloud.row_step = in.take<std::uint32_t>();
  cloud.is_bigendian = in.take<std::uint8_t>() & 1;
  static const char* names[] = {"x", "y", "z", "intensity", "t", "ring"};
  const int nfields = in.take<std::uint8_t>() % 7;
  for (int k = 0; k < nfields; ++k) {
    sensor_msgs::PointField f;
    f.name = names[in.take<std::uint8_t>() % 6];
    f.offset = in.take<std::uint32_t>();
    f.datatype = in.take<std::uint8_t>();
    f.count = 1;
    cloud.fields.push_back(f);
  }
  cloud.data.assign(in.p, in.p + in.n);
  pcl::PointCloud<pcl::PointXYZI> scan;
  std::vector<float> t;
  try {
    detail::pointCloud2ToScan(cloud, "fuzz.bag:/points", scan, t);
  } catch (const std::runtime_error&) {
  }

  Bytes again{data, size};
  sensor_msgs::NavSatFix fix;
  fix.latitude = again.take<double>();
  fix.longitude = again.take<double>();
  fix.altitude = again.take<double>();
  fix.status.status = again.take<std::int8_t>();
  fix.position_covariance_type = again.take<std::uint8_t>() % 4;
  for (auto& c : fix.position_covariance)
    c = again.take<double>();
  try {
    EnuConverter enu(Eigen::Vector3d(48.0, 11.0, 500.0));
    detail::navSatFixToFix(fix, 1.0, enu, "fuzz.bag:/fix");
  } catch (const std::runtime_error&) {
  }
  sensor_msgs::Imu imu;
  imu.orientation.w = again.take<double>();
  imu.orientation.x = again.take<double>();
  imu.orientation.y = again.take<double>();
  imu.orientation.z = again.take<double>();
  for (auto& c : imu.orientation_covariance)
    c = again.take<double>();
  try {
    detail::imuToSample(imu, 1.0, "fuzz.bag:/imu");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
