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

std::shared_ptr<KittiRawDataset>
KittiRawDataset::open(const std::string& drive_dir,
                      const std::optional<Eigen::Vector3d>& enu_origin)
{
  const fs::path dir(drive_dir);
  if (!fs::is_directory(dir))
    throw std::runtime_error(drive_dir + ": not a folder");
  std::shared_ptr<KittiRawDataset> ds(new KittiRawDataset);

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

  DatasetInfo& info = ds->info_;
  info.kind = "KITTI raw";
  info.path = drive_dir;
  info.num_scans = ds->scan_files_.size();
  info.num_gnss = ds->gnss_.size();
  info.num_imu = ds->imu_.size();
  const auto& span = ds->scan_stamps_.empty() ? oxts_stamps : ds->scan_stamps_;
  if (!span.empty()) {
    info.first_stamp = span.front();
    info.last_stamp = span.back();
  }
  if (enu.hasOrigin())
    info.enu_origin_lat_lon_alt = enu.origin();
  return ds;
}

const DatasetInfo&
KittiRawDataset::info() const
{
  return info_;
}

Frame
KittiRawDataset::frame(std::size_t i) const
{
  if (i >= scan_files_.size())
    throw std::out_of_range("KittiRawDataset::frame: index " + std::to_string(i)
                            + " out of range (" + std::to_string(scan_files_.size())
                            + " scans in " + info_.path + ")");
  return detail::loadFrame(i, scan_stamps_[i], scan_files_[i], gnss_, imu_);
}

const std::vector<GnssFix>&
KittiRawDataset::gnss() const
{
  return gnss_;
}

const std::vector<ImuSample>&
KittiRawDataset::imu() const
{
  return imu_;
}

const std::vector<OxtsRecord>&
KittiRawDataset::oxts() const
{
  return oxts_;
}

} // namespace io
} // namespace pcl_penalty_icp
