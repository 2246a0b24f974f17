#include <pcl_penalty_icp/io/atomic_file.h>
#include <pcl_penalty_icp/io/cloud_io.h>

#include "text_table.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace pcl_penalty_icp {
namespace io {

static_assert(sizeof(float) == 4, "KITTI .bin needs 32-bit floats");
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "KITTI .bin reading assumes a little-endian host"
#endif

void
loadKittiBin(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& scan)
{
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec)
    throw std::runtime_error(path + ": cannot open KITTI scan (" + ec.message() + ")");
  if (size % 16 != 0)
    throw std::runtime_error(
        path + ": size " + std::to_string(size)
        + " bytes is not a multiple of 16 (x y z reflectance float32 "
          "records): truncated KITTI .bin");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(path + ": cannot open KITTI scan");
  const std::size_t n = size / 16;
  std::vector<float> buf(n * 4);
  in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size)
    throw std::runtime_error(path + ": read error after " + std::to_string(in.gcount())
                             + " bytes");
  scan.clear();
  scan.resize(n);
  static const char* names[] = {"x", "y", "z", "reflectance"};
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) {
      const float v = buf[4 * i + k];
      if (!std::isfinite(v) || (k < 3 && std::abs(v) > kMaxScanCoordinate))
        throw std::runtime_error(
            path + ": point " + std::to_string(i) + " has " + names[k] + " = "
            + detail::formatDouble(v)
            + (std::isfinite(v) ? ", beyond the plausible "
                                      + detail::formatDouble(kMaxScanCoordinate) + " m"
                                : ", not finite")
            + " (not a KITTI .bin scan, or a corrupt one)");
    }
    auto& p = scan[i];
    p.x = buf[4 * i];
    p.y = buf[4 * i + 1];
    p.z = buf[4 * i + 2];
    p.intensity = buf[4 * i + 3];
  }
  scan.width = static_cast<std::uint32_t>(n);
  scan.height = 1;
  scan.is_dense = true;
}

void
saveKittiBin(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& scan)
{
  std::vector<float> buf;
  buf.reserve(scan.size() * 4);
  for (const auto& p : scan) {
    buf.push_back(p.x);
    buf.push_back(p.y);
    buf.push_back(p.z);
    buf.push_back(p.intensity);
  }
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error("cannot open " + tmp);
    out.write(reinterpret_cast<const char*>(buf.data()),
              static_cast<std::streamsize>(buf.size() * sizeof(float)));
    out.flush();
    if (!out)
      throw std::runtime_error("write to " + tmp + " failed");
  });
}

void
loadScanFile(const std::string& path,
             pcl::PointCloud<pcl::PointXYZI>& scan,
             std::vector<float>& point_time)
{
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".bin") {
    point_time.clear();
    loadKittiBin(path, scan);
  } else if (ext == ".pcd") {
    loadScanPcd(path, scan, point_time);
  } else {
    throw std::runtime_error(path + ": unknown scan format '" + ext
                             + "' (expected .bin or .pcd)");
  }
}

} // namespace io
} // namespace pcl_penalty_icp
