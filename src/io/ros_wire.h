/**
 * \file ros_wire.h
 * \brief Private (librosbag builds only): sensor_msgs messages deserialized from their
 *        ROS 1 wire bytes only after every length prefix was checked against the
 *        bytes there are.
 *
 * roscpp's deserializer resizes a vector or string to the length a message claims
 * before it reads the bytes, so a lying length (a malicious or corrupt bag) costs up
 * to 4 GB per field, or std::bad_alloc, before its StreamOverrunException. The walk
 * here reads the wire layout (ROS 1 serialization: little-endian fixed-size fields,
 * uint32 length before each string and array) without allocating.
 */
#pragma once

#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>

#include <cstdint>
#include <string>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

/** \brief The message of type T (sensor_msgs PointCloud2, NavSatFix or Imu) held in
 * `size` wire bytes. Throws std::runtime_error "<where>: <type>: ..." when a length
 * runs past the bytes, or bytes are left over after the message. */
template <typename T>
T deserializeChecked(const std::uint8_t* data,
                     std::size_t size,
                     const std::string& where);

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
