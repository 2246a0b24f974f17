#include <pcl_penalty_icp/io/kitti_raw_format.h>
#include <pcl_penalty_icp/io/scan_folder_dataset.h>

#include "scan_files.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace pcl_penalty_icp {
namespace io {

bool
ScanFolderDataset::looksLike(const std::string& dir)
{
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return false;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const auto ext = it->path().extension();
    if (it->is_regular_file() && (ext == ".bin" || ext == ".pcd"))
      return true;
  }
  return false;
}

ScanFolderDataset::Ptr
ScanFolderDataset::open(const std::string& dir_str, double scan_period)
{
  const fs::path dir(dir_str);
  if (!fs::is_directory(dir))
    throw std::runtime_error(dir_str + ": not a folder");
  if (!(scan_period > 0.0) || !std::isfinite(scan_period))
    throw std::runtime_error("ScanFolderDataset: scan_period must be positive");
  Ptr ds(new ScanFolderDataset);
  ds->scan_files_ = detail::listScanFiles(dir_str);
  if (ds->scan_files_.empty())
    throw std::runtime_error(dir_str
                             + ": no scans (.bin or .pcd files) in this folder");

  for (const fs::path& ts :
       {dir / "timestamps.txt", dir.parent_path() / "timestamps.txt"}) {
    if (fs::is_regular_file(ts)) {
      ds->scan_stamps_ = readTimestamps(ts.string());
      if (ds->scan_stamps_.size() != ds->scan_files_.size())
        throw std::runtime_error(
            ts.string() + ": " + std::to_string(ds->scan_stamps_.size())
            + " timestamps for " + std::to_string(ds->scan_files_.size()) + " scans in "
            + dir_str);
      ds->stamp_source_ = ts.string();
      break;
    }
  }
  if (ds->stamp_source_.empty())
    for (std::size_t i = 0; i < ds->scan_files_.size(); ++i)
      ds->scan_stamps_.push_back(static_cast<double>(i) * scan_period);

  ds->fillInfo(fs::path(ds->scan_files_.front()).extension() == ".bin"
                   ? "scan folder (KITTI .bin)"
                   : "scan folder (PCD)",
               dir_str);
  // KITTI-style .bin scans have no time field: they are taken as KITTI velodyne
  // sweeps (frame.h). PCD scans carry their own `t` field or are taken as they are.
  if (fs::path(ds->scan_files_.front()).extension() == ".bin")
    ds->info_.sweep = SweepTiming::kitti();
  return ds;
}

} // namespace io
} // namespace pcl_penalty_icp
