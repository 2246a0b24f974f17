/**
 * \file scan_folder_dataset.h
 * \brief Reader of a plain folder of scans (KITTI `.bin` or `.pcd`), no GNSS or IMU:
 *        the input of baseline mapping with a constant-velocity prior.
 *
 * Scans are the `.bin` or `.pcd` files directly in DIR, sorted by name (one kind only).
 * Stamps come from `DIR/timestamps.txt`, else from `DIR/../timestamps.txt` (the KITTI
 * `velodyne_points/{data,timestamps.txt}` layout), one per scan, KITTI date-time or
 * seconds; without either, scan i is stamped i * scan_period. `.bin` folders declare
 * the KITTI velodyne sweep timing (SweepTiming::kitti(): stamp at mid-sweep), PCD
 * folders none (their points carry a `t` field, or are taken as undistorted).
 */
#pragma once

#include <pcl_penalty_icp/io/scan_file_dataset.h>

namespace pcl_penalty_icp {
namespace io {

/** \brief Folder-of-scans reader (scans read lazily in frame()); its GNSS and IMU
 * streams are empty. */
class ScanFolderDataset : public ScanFileDataset
{
public:
  using Ptr = pcl::shared_ptr<ScanFolderDataset>;
  using ConstPtr = pcl::shared_ptr<const ScanFolderDataset>;

  /** \brief Opens DIR. Throws std::runtime_error naming DIR when it holds no scans or
   * both kinds, or naming the timestamps file when its count disagrees. */
  static Ptr open(const std::string& dir, double scan_period = 0.1);

  /** \brief True when DIR directly holds at least one `.bin` or `.pcd` file. */
  static bool looksLike(const std::string& dir);

  /** \brief Where the stamps came from: a timestamps file path, or "" when they are
   * index * scan_period. */
  const std::string&
  stampSource() const
  {
    return stamp_source_;
  }

private:
  ScanFolderDataset()
  : ScanFileDataset(ScanFormat::ByExtension)
  {}
  std::string stamp_source_;
};

} // namespace io
} // namespace pcl_penalty_icp
