#include "scan_files.h"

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

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
