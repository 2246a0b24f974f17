/**
 * \file ros_conversions.h
 * \brief Private (librosbag builds only): sensor_msgs messages to io records.
 */
#pragma once

#include <pcl_penalty_icp/io/enu.h>
#include <pcl_penalty_icp/io/frame.h>

#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>

#include <optional>
#include <string>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

/** \brief Header stamp in seconds, or `fallback` when the header stamp is zero. */
double stampOf(const std_msgs::Header& h, double fallback);

/** \brief Fills a scan (and per-point times relative to the header stamp) from a
 * PointCloud2; throws "<where>: ..." for big-endian data, missing x/y/z, unsupported
 * field types or a data size that does not match width * height * point_step. */
void pointCloud2ToScan(const sensor_msgs::PointCloud2& msg,
                       const std::string& where,
                       pcl::PointCloud<pcl::PointXYZI>& scan,
                       std::vector<float>& point_time);

/** \brief A fix in the map frame (see RosbagDataset for the covariance defaults).
 * A NO_FIX message or one with a NaN position becomes a NoFix record. Throws
 * "<where>: ..." for an out-of-range latitude/longitude. */
GnssFix navSatFixToFix(const sensor_msgs::NavSatFix& msg,
                       double stamp,
                       EnuConverter& enu,
                       const std::string& where);

/** \brief The orientation sample, or none when the message has no orientation.
 * Throws "<where>: ..." for a non-unit quaternion. */
std::optional<ImuSample>
imuToSample(const sensor_msgs::Imu& msg, double stamp, const std::string& where);

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
