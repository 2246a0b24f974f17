// Fuzzes the checked deserialization of sensor_msgs wire bytes (what a bag holds):
// the first byte picks PointCloud2, NavSatFix or Imu, the rest are the message's
// ROS 1 serialized bytes; a message that passes is converted as the bag reader does.
#include <pcl_penalty_icp/io/enu.h>

#include "ros_conversions.h"
#include "ros_wire.h"

#include <stdexcept>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace pcl_penalty_icp::io;
  if (size == 0)
    return 0;
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  try {
    switch (data[0] % 3) {
    case 0: {
      const auto msg
          = detail::deserializeChecked<sensor_msgs::PointCloud2>(body, n, "fuzz.bag");
      pcl::PointCloud<pcl::PointXYZI> scan;
      std::vector<float> t;
      detail::pointCloud2ToScan(msg, "fuzz.bag:/points", scan, t);
      break;
    }
    case 1: {
      const auto msg
          = detail::deserializeChecked<sensor_msgs::NavSatFix>(body, n, "fuzz.bag");
      EnuConverter enu(Eigen::Vector3d(48.0, 11.0, 500.0));
      detail::navSatFixToFix(msg, 1.0, enu, "fuzz.bag:/fix");
      break;
    }
    default: {
      const auto msg
          = detail::deserializeChecked<sensor_msgs::Imu>(body, n, "fuzz.bag");
      detail::imuToSample(msg, 1.0, "fuzz.bag:/imu");
    }
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
