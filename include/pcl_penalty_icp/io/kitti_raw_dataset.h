/**
 * \file kitti_raw_dataset.h
 * \brief Reader of a KITTI raw drive folder.
 *
 * Layout of DRIVE (e.g. 2011_09_26/2011_09_26_drive_0001_sync):
 *  - DRIVE/velodyne_points/data/NNNNNNNNNN.bin  scans (optional: without them the
 *    dataset holds only the GNSS/IMU streams, size() == 0);
 *  - DRIVE/velodyne_points/timestamps.txt       scan stamps (if absent, the OXTS stamps
 *    are used when the counts agree, as in the synced drives);
 *  - DRIVE/oxts/data/NNNNNNNNNN.txt + DRIVE/oxts/timestamps.txt  OXTS records;
 *  - calib_imu_to_velo.txt in DRIVE or its parent (the date folder).
 * GNSS: the OXTS position (the IMU, so the lever arm is T_scan_imu's translation),
 * covariance from pos_accuracy (see oxtsToFix). IMU: the OXTS attitude with its true
 * heading, given as-is (see oxtsToImu). Sweep timing: SweepTiming::kitti() (the scan
 * stamps are the camera triggers, with the lidar facing forward: mid-sweep).
 */
#pragma once

#include <pcl_penalty_icp/io/kitti_raw_format.h>
#include <pcl_penalty_icp/io/scan_file_dataset.h>

#include <optional>

namespace pcl_penalty_icp {
namespace io {

/** \brief KITTI raw drive reader (scans read lazily in frame()). */
class KittiRawDataset : public ScanFileDataset
{
public:
  using Ptr = pcl::shared_ptr<KittiRawDataset>;
  using ConstPtr = pcl::shared_ptr<const KittiRawDataset>;

  /** \brief Opens DRIVE; the ENU origin is `enu_origin` or the first OXTS fix. Throws
   * std::runtime_error naming the file and the problem. */
  static Ptr open(const std::string& drive_dir,
                  const std::optional<Eigen::Vector3d>& enu_origin = std::nullopt);

  /** \brief True when DRIVE has an `oxts/data` folder. */
  static bool looksLike(const std::string& drive_dir);

  /** \brief The parsed OXTS records, in stamp order. */
  const std::vector<OxtsRecord>&
  oxts() const
  {
    return oxts_;
  }

private:
  KittiRawDataset()
  : ScanFileDataset(ScanFormat::ByExtension)
  {}
  std::vector<OxtsRecord> oxts_;
};

} // namespace io
} // namespace pcl_penalty_icp
