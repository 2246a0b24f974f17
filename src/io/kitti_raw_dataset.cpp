#include <pcl_penalty_icp/io/kitti_raw_dataset.h>

#include "scan_files.h"

#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace pcl_penalty_icp {
namespace io {

bool
KittiRawDataset::looksLike(const std::string& drive_dir)
{
  std::error_code ec;
  return fs::is_directory(fs::path(drive_dir) / "oxts" / "data", ec);
}

KittiRawDataset::Ptr
KittiRawDataset::open(const std::string& drive_dir,
                      const std::optional<Eigen::Vector3d>& enu_origin)
{
  const fs::path dir(drive_dir);
  if (!fs::is_directory(dir))
    throw std::runtime_error(drive_dir + ": not a folder");
  Ptr ds(new KittiRawDataset);

  std::vector<double> oxts_stamps;
  readOxtsFolder((dir / "oxts").string(), ds->oxts_, oxts_stamps);
  EnuConverter enu;
  if (enu_origin)
    enu.setOrigin(*enu_origin);
  for (std::size_t i = 0; i < ds->oxts_.size(); ++i) {
    ds->gnss_.push_back(oxtsToFix(ds->oxts_[i], oxts_stamps[i], enu));
    ds->imu_.push_back(oxtsToImu(ds->oxts_[i], oxts_stamps[i]));
  }

  fs::path calib = dir / "calib_imu_to_velo.txt";
  if (!fs::is_regular_file(calib))
    calib = dir.parent_path() / "calib_imu_to_velo.txt";
  if (!fs::is_regular_file(calib))
    throw std::runtime_error((dir / "calib_imu_to_velo.txt").string()
                             + ": missing (looked in the drive folder and its parent)");
  ds->info_.extrinsics.T_scan_imu = readKittiRigidCalib(calib.string());
  ds->info_.extrinsics.gnss_lever_arm_scan
      = ds->info_.extrinsics.T_scan_imu.translation();

  const fs::path velo = dir / "velodyne_points";
  if (fs::is_directory(velo / "data")) {
    ds->scan_files_ = detail::listScanFiles((velo / "data").string());
    const fs::path ts = velo / "timestamps.txt";
    if (fs::is_regular_file(ts)) {
      ds->scan_stamps_ = readTimestamps(ts.string());
      if (ds->scan_stamps_.size() != ds->scan_files_.size())
        throw std::runtime_error(
            ts.string() + ": " + std::to_string(ds->scan_stamps_.size())
            + " timestamps for " + std::to_string(ds->scan_files_.size()) + " scans in "
            + (velo / "data").string());
    } else if (ds->scan_files_.size() == oxts_stamps.size()) {
      ds->scan_stamps_ = oxts_stamps;
    } else {
      throw std::runtime_error(ts.string() + ": missing, and the "
                               + std::to_string(ds->scan_files_.size())
                               + " scans do not match the "
                               + std::to_string(oxts_stamps.size()) + " OXTS records");
    }
  }

  // Without scans the time span is the OXTS one (the GNSS stream has its stamps).
  ds->fillInfo("KITTI raw", drive_dir);
  // The stamps are the camera triggers, when the HDL-64E faces forward (frame.h).
  ds->info_.sweep = SweepTiming::kitti();
  if (enu.hasOrigin())
    ds->info_.enu_origin_lat_lon_alt = enu.origin();
  return ds;
}

} // namespace io
} // namespace pcl_penalty_icp
