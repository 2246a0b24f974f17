/**
 * \file rosbag_dataset.h
 * \brief Reader of ROS 1 bags (Debian's librosbag): sensor_msgs/PointCloud2 scans,
 *        sensor_msgs/NavSatFix fixes (with position_covariance) and sensor_msgs/Imu
 *        orientations, synchronised by header stamp.
 *
 * Built when CMake finds librosbag (RosbagDataset::available() says so at run time;
 * otherwise open() throws). PointCloud2 fields: x y z (FLOAT32/FLOAT64), optional
 * intensity (any numeric type) and an optional per-point time: `t` (UINT32 ns or
 * FLOAT32 s, Ouster-style), `time` (FLOAT32 s, Velodyne-style) or `offset_time`
 * (UINT32 ns, Livox-style), all relative to the header stamp.
 */
#pragma once

#include <pcl_penalty_icp/io/dataset.h>

#include <memory>
#include <optional>
#include <string>

namespace pcl_penalty_icp {
namespace io {

/** \brief Topics and options of a bag. An empty topic is chosen automatically when
 * the bag has exactly one topic of the type (none: the stream stays empty; several:
 * open() throws, listing them). A named topic must exist. */
struct RosbagOptions
{
  std::string points_topic; ///< sensor_msgs/PointCloud2
  std::string gnss_topic;   ///< sensor_msgs/NavSatFix
  std::string imu_topic;    ///< sensor_msgs/Imu
  /// ENU origin (lat, lon deg, alt m); by default the first fix with a position.
  std::optional<Eigen::Vector3d> enu_origin;
};

/** \brief ROS 1 bag reader; scans are deserialised lazily in frame(). NavSatFix
 * status maps through gnssStatusFromNavSat; without a covariance
 * (COVARIANCE_TYPE_UNKNOWN) the fix gets a default sigma per status (Single 2 m,
 * Float 0.3 m, Fixed 0.03 m; vertical twice). Imu messages without orientation
 * (orientation_covariance[0] == -1) are skipped; rpy_stddev is the square root of the
 * orientation covariance diagonal when given. */
class RosbagDataset : public Dataset
{
public:
  using Ptr = pcl::shared_ptr<RosbagDataset>;
  using ConstPtr = pcl::shared_ptr<const RosbagDataset>;

  /** \brief Opens `bag_path`. Throws std::runtime_error naming the bag when it cannot
   * be read, a requested topic is missing or of the wrong type, or a message is
   * malformed (non-finite or out-of-range values, unsupported point fields). */
  static Ptr open(const std::string& bag_path, const RosbagOptions& options = {});

  /** \brief True when `path` is a regular file starting with "#ROSBAG V2.0". */
  static bool looksLike(const std::string& path);

  /** \brief True when the library was built with librosbag. */
  static bool available();

  ~RosbagDataset() override;

  /** \brief The topics actually read (resolved when chosen automatically). */
  const RosbagOptions&
  topics() const
  {
    return topics_;
  }

protected:
  void loadScan(std::size_t i,
                pcl::PointCloud<pcl::PointXYZI>& scan,
                std::vector<float>& point_time) const override;

private:
  RosbagDataset();
  struct Impl; ///< the open bag and the scan index (librosbag types)
  std::unique_ptr<Impl> impl_;
  RosbagOptions topics_;
};

} // namespace io
} // namespace pcl_penalty_icp
