#include "scan_files.h"

#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/frame_sync.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace pcl_penalty_icp {
namespace io {
namespace detail {

std::vector<std::string>
listScanFiles(const std::string& dir)
{
  std::vector<std::string> bin, pcd;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file())
      continue;
    const auto ext = it->path().extension();
    if (ext == ".bin")
      bin.push_back(it->path().string());
    else if (ext == ".pcd")
      pcd.push_back(it->path().string());
  }
  if (ec)
    throw std::runtime_error(dir + ": cannot list folder (" + ec.message() + ")");
  if (!bin.empty() && !pcd.empty())
    throw std::runtime_error(dir + ": holds both .bin and .pcd scans ("
                             + std::to_string(bin.size()) + " and "
                             + std::to_string(pcd.size()) + "); keep one kind");
  auto& files = bin.empty() ? pcd : bin;
  std::sort(files.begin(), files.end());
  return files;
}

Frame
loadFrame(std::size_t index,
          double stamp,
          const std::string& file,
          const std::vector<GnssFix>& gnss,
          const std::vector<ImuSample>& imu)
{
  Frame f;
  f.index = index;
  f.stamp = stamp;
  f.scan.reset(new pcl::PointCloud<pcl::PointXYZI>);
  loadScanFile(file, *f.scan, f.point_time);
  f.gnss = interpolateFix(gnss, stamp);
  f.imu = interpolateImu(imu, stamp);
  return f;
}

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
