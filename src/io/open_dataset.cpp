#include <pcl_penalty_icp/io/kitti_raw_dataset.h>
#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/io/open_dataset.h>
#include <pcl_penalty_icp/io/scan_folder_dataset.h>

#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace pcl_penalty_icp {
namespace io {

namespace {

/// Up to five entry names of `dir`, for the unknown-layout message.
std::string
someEntries(const fs::path& dir, std::size_t& count)
{
  std::string names;
  count = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (count++ < 5)
      names += (names.empty() ? "" : ", ") + it->path().filename().string()
               + (it->is_directory() ? "/" : "");
  }
  if (count > 5)
    names += ", ...";
  return names;
}

} // namespace

Dataset::Ptr
openDataset(const std::string& path, const OpenDatasetOptions& options)
{
  const fs::path p(path);
  std::error_code ec;
  if (!fs::exists(p, ec))
    throw std::runtime_error(path + ": does not exist");

  if (fs::is_regular_file(p, ec)) {
    if (RosbagDataset::looksLike(path)) {
      RosbagOptions bag = options.bag;
      if (!bag.enu_origin)
        bag.enu_origin = options.enu_origin;
      return RosbagDataset::open(path, bag);
    }
    throw std::runtime_error(path
                             + (p.extension() == ".bag"
                                    ? ": not a ROS 1 bag (no '#ROSBAG V2.0' header)"
                                    : ": a file that is not a ROS 1 bag; give a "
                                      "dataset folder or a .bag file"));
  }
  if (!fs::is_directory(p, ec))
    throw std::runtime_error(path + ": neither a folder nor a ROS bag file");

  if (NativeDataset::looksLike(path))
    return NativeDataset::open(path);
  if (KittiRawDataset::looksLike(path))
    return KittiRawDataset::open(path, options.enu_origin);
  if (ScanFolderDataset::looksLike(path))
    return ScanFolderDataset::open(path, options.scan_period);
  const fs::path velo = p / "velodyne_points" / "data";
  if (ScanFolderDataset::looksLike(velo.string()))
    return ScanFolderDataset::open(velo.string(), options.scan_period);

  std::size_t count = 0;
  const std::string names = someEntries(p, count);
  if (count == 0)
    throw std::runtime_error(path + ": empty folder, no dataset to read");
  if (fs::exists(p / "scans.csv") || fs::is_directory(p / "scans"))
    throw std::runtime_error(path
                             + ": unfinished pcl_penalty_icp dataset (scans but "
                               "no manifest.yaml: the writer did not finish)");
  throw std::runtime_error(
      path + ": unknown layout (found " + names
      + "); expected a pcl_penalty_icp dataset (manifest.yaml), a KITTI raw drive "
        "(oxts/data), a folder of .bin/.pcd scans (or velodyne_points/data), or a "
        ".bag");
}

} // namespace io
} // namespace pcl_penalty_icp
