#include "ros_wire.h"

#include <ros/serialization.h>

#include <cstring>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

namespace {

/// A cursor over wire bytes that refuses to move past their end.
class Wire
{
public:
  Wire(const std::uint8_t* p, std::size_t n, const std::string& where, const char* type)
  : p_(p)
  , left_(n)
  , where_(where)
  , type_(type)
  {}

  void
  skip(std::uint64_t n, const char* what)
  {
    if (n > left_)
      throw std::runtime_error(where_ + ": " + type_ + ": " + what + " needs "
                               + std::to_string(n) + " bytes, the message has "
                               + std::to_string(left_) + " left (truncated or lying)");
    p_ += n;
    left_ -= static_cast<std::size_t>(n);
  }
  std::uint32_t
  u32(const char* what)
  {
    const std::uint8_t* at = p_;
    skip(4, what);
    return static_cast<std::uint32_t>(at[0]) | static_cast<std::uint32_t>(at[1]) << 8
           | static_cast<std::uint32_t>(at[2]) << 16
           | static_cast<std::uint32_t>(at[3]) << 24;
  }
  /// uint32 length, then that many bytes.
  void
  string(const char* what)
  {
    skip(u32(what), what);
  }
  /// std_msgs/Header: seq, stamp (sec, nsec), frame_id.
  void
  header()
  {
    skip(12, "header");
    string("header.frame_id");
  }
  void
  end()
  {
    if (left_ != 0)
      throw std::runtime_error(where_ + ": " + type_ + ": " + std::to_string(left_)
                               + " bytes after the end of the message");
  }
  std::size_t
  left() const
  {
    return left_;
  }

private:
  const std::uint8_t* p_;
  std::size_t left_;
  const std::string& where_;
  const char* type_;
};

void
walk(Wire& w, const sensor_msgs::PointCloud2*)
{
  w.header();
  w.skip(8, "height and width");
  const std::uint32_t n = w.u32("fields");
  // A PointField is at least 13 bytes (name length, offset, datatype, count).
  if (n > w.left() / 13)
    w.skip(std::uint64_t{n} * 13, "fields");
  for (std::uint32_t i = 0; i < n; ++i) {
    w.string("field name");
    w.skip(9, "field offset, datatype and count");
  }
  w.skip(9, "is_bigendian, point_step and row_step");
  w.string("data");
  w.skip(1, "is_dense");
}

void
walk(Wire& w, const sensor_msgs::NavSatFix*)
{
  w.header();
  w.skip(3, "status");
  w.skip(3 * 8 + 9 * 8 + 1, "position and covariance");
}

void
walk(Wire& w, const sensor_msgs::Imu*)
{
  w.header();
  w.skip(4 * 8 + 9 * 8, "orientation and its covariance");
  w.skip(2 * (3 * 8 + 9 * 8), "rates, accelerations and their covariances");
}

} // namespace

template <typename T>
T
deserializeChecked(const std::uint8_t* data, std::size_t size, const std::string& where)
{
  Wire w(data, size, where, ros::message_traits::DataType<T>::value());
  walk(w, static_cast<const T*>(nullptr));
  w.end();
  T msg;
  // The walk proved every length fits, so this allocates no more than `size` bytes.
  ros::serialization::IStream in(const_cast<std::uint8_t*>(data),
                                 static_cast<std::uint32_t>(size));
  ros::serialization::deserialize(in, msg);
  return msg;
}

template sensor_msgs::PointCloud2 deserializeChecked<sensor_msgs::PointCloud2>(
    const std::uint8_t*, std::size_t, const std::string&);
template sensor_msgs::NavSatFix deserializeChecked<sensor_msgs::NavSatFix>(
    const std::uint8_t*, std::size_t, const std::string&);
template sensor_msgs::Imu deserializeChecked<sensor_msgs::Imu>(const std::uint8_t*,
                                                               std::size_t,
                                                               const std::string&);

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
