/**
 * \file dataset.h
 * \brief The one dataset interface the mapper consumes; every reader implements it.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>

#include <memory>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief What a reader found, printed before mapping starts. */
struct DatasetInfo
{
  std::string kind;         ///< e.g. "pcl_penalty_icp dataset", "KITTI raw", "ROS bag"
  std::string path;
  std::size_t num_scans = 0;
  std::size_t num_gnss = 0;
  std::size_t num_imu = 0;
  double first_stamp = 0.0;
  double last_stamp = 0.0;
  Extrinsics extrinsics;
  /// Geodetic origin of the map (ENU) frame when known (lat, lon in deg, alt in m).
  std::optional<Eigen::Vector3d> enu_origin_lat_lon_alt;

  /** \brief One human-readable line per fact. */
  std::string
  summary() const;
};

/** \brief A sequence of frames with random access.
 *
 * Readers load the stamps, GNSS and IMU streams when opened and read scans lazily in
 * frame(); errors (missing or malformed files) throw std::runtime_error naming the
 * file and what is wrong.
 */
class Dataset
{
public:
  using Ptr = std::shared_ptr<Dataset>;
  virtual ~Dataset() = default;

  virtual const DatasetInfo&
  info() const = 0;

  std::size_t
  size() const
  {
    return info().num_scans;
  }

  /** \brief Scan i with GNSS and IMU synchronised to its stamp. Throws on I/O errors. */
  virtual Frame
  frame(std::size_t i) const = 0;

  /** \brief The raw streams (all records, sorted by stamp). */
  virtual const std::vector<GnssFix>&
  gnss() const = 0;
  virtual const std::vector<ImuSample>&
  imu() const = 0;
};

} // namespace io
} // namespace pcl_penalty_icp
