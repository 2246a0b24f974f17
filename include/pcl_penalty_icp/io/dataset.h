/**
 * \file dataset.h
 * \brief The dataset base class the mapper consumes; every reader derives from it.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>
#include <pcl_penalty_icp/io/heading_reference.h>

#include <pcl/memory.h>

#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief What a reader found, printed before mapping starts. */
struct DatasetInfo
{
  std::string kind; ///< e.g. "pcl_penalty_icp dataset", "KITTI raw", "ROS bag"
  std::string path;
  std::size_t num_scans = 0;
  std::size_t num_gnss = 0;
  std::size_t num_imu = 0;
  double first_stamp = 0.0;
  double last_stamp = 0.0;
  Extrinsics extrinsics;
  /// Timing of the points inside a sweep when the scans have no time field (each
  /// reader declares its own; default: not known).
  SweepTiming sweep;
  /// Geodetic origin of the map (ENU) frame when known (lat, lon in deg, alt in m).
  std::optional<Eigen::Vector3d> enu_origin_lat_lon_alt;
  /// What the IMU yaw is measured against (a native manifest's `imu_heading`).
  HeadingReference imu_heading = HeadingReference::Magnetic;

  /** \brief One human-readable line per fact. */
  std::string summary() const;
};

/** \brief A sequence of frames with random access.
 *
 * The base class holds what every reader has: the scan stamps, the GNSS and IMU
 * streams and the DatasetInfo. A reader fills them when opened and implements
 * loadScan(), so scans are read lazily in frame(); errors (missing or malformed
 * files) throw std::runtime_error naming the file and what is wrong.
 */
class Dataset
{
public:
  using Ptr = pcl::shared_ptr<Dataset>;
  using ConstPtr = pcl::shared_ptr<const Dataset>;

  virtual ~Dataset() = default;

  const DatasetInfo&
  info() const
  {
    return info_;
  }

  std::size_t
  size() const
  {
    return scan_stamps_.size();
  }

  /** \brief Scan i with GNSS and IMU synchronised to its stamp. Throws
   * std::out_of_range when i >= size(), std::runtime_error on I/O errors. */
  Frame frame(std::size_t i) const;

  /** \brief Replaces the reader's sweep timing (e.g. a PCD folder of nuScenes sweeps,
   * which no reader can recognise); every frame read afterwards carries it. */
  void
  setSweepTiming(const SweepTiming& sweep)
  {
    info_.sweep = sweep;
  }

  /** \brief The raw GNSS stream (all records, sorted by stamp). */
  const std::vector<GnssFix>&
  gnss() const
  {
    return gnss_;
  }

  /** \brief The raw IMU stream (all records, sorted by stamp). */
  const std::vector<ImuSample>&
  imu() const
  {
    return imu_;
  }

protected:
  Dataset() = default;

  /** \brief Reads scan i (i < size()) into `scan`, with its per-point time offsets
   * when the source has them. Throws std::runtime_error naming the source. */
  virtual void loadScan(std::size_t i,
                        pcl::PointCloud<pcl::PointXYZI>& scan,
                        std::vector<float>& point_time) const = 0;

  /** \brief Where DatasetInfo's time span comes from when there are no scans. */
  enum class SpanWithoutScans {
    Zero,   ///< first_stamp = last_stamp = 0
    Streams ///< the GNSS stream, else the IMU stream
  };

  /** \brief Sets info_'s kind, path, counts and time span from the stored streams;
   * the extrinsics and the ENU origin are the reader's to set. */
  void fillInfo(const std::string& kind,
                const std::string& path,
                SpanWithoutScans span = SpanWithoutScans::Streams);

  /** \brief Checks that the GNSS and the IMU stamps are finite and strictly increasing
   * (checkMonotonic); `gnss_what` and `imu_what` name the streams in the error. */
  void checkStreamStamps(const std::string& gnss_what,
                         const std::string& imu_what) const;

  DatasetInfo info_;
  std::vector<double> scan_stamps_; ///< one per scan, strictly increasing
  std::vector<GnssFix> gnss_;
  std::vector<ImuSample> imu_;
};

} // namespace io
} // namespace pcl_penalty_icp
