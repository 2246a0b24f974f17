#include <pcl_penalty_icp/io/atomic_file.h>
#include <pcl_penalty_icp/io/cloud_io.h>

#include "pcd_check.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/register_point_struct.h>

#include <fstream>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {
namespace detail {
/// Scan point with a per-point time offset, only used for the PCD files.
struct EIGEN_ALIGN16 PointXYZIT
{
  PCL_ADD_POINT4D;
  float intensity;
  float t;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp

POINT_CLOUD_REGISTER_POINT_STRUCT(
    pcl_penalty_icp::io::detail::PointXYZIT,
    (float, x, x)(float, y, y)(float, z, z)(float, intensity, intensity)(float, t, t))

namespace pcl_penalty_icp {
namespace io {

namespace {

/// PCL refuses to write empty clouds; an empty scan is still a valid PCD.
void
writeEmptyPcd(const std::string& path, bool with_t)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
      << (with_t ? "FIELDS x y z intensity t\nSIZE 4 4 4 4 4\nTYPE F F F F F\n"
                   "COUNT 1 1 1 1 1\n"
                 : "FIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
                   "COUNT 1 1 1 1\n")
      << "WIDTH 0\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA binary\n";
  out.flush();
  if (!out)
    throw std::runtime_error("write to " + path + " failed");
}

template <typename CloudT>
void
checkedPcdWrite(const std::string& tmp, const CloudT& cloud)
{
  if (pcl::io::savePCDFileBinary(tmp, cloud) != 0)
    throw std::runtime_error("PCL could not write a binary PCD to " + tmp);
}

} // namespace

void
saveScanPcd(const std::string& path,
            const pcl::PointCloud<pcl::PointXYZI>& scan,
            const std::vector<float>& point_time)
{
  if (!point_time.empty() && point_time.size() != scan.size())
    throw std::runtime_error("cannot write " + path + ": "
                             + std::to_string(point_time.size()) + " point times for "
                             + std::to_string(scan.size()) + " points");
  const bool with_t = !point_time.empty();
  writeFileAtomically(path, [&](const std::string& tmp) {
    if (scan.empty()) {
      writeEmptyPcd(tmp, with_t);
    } else if (!with_t) {
      checkedPcdWrite(tmp, scan);
    } else {
      pcl::PointCloud<detail::PointXYZIT> cloud;
      cloud.resize(scan.size());
      for (std::size_t i = 0; i < scan.size(); ++i) {
        auto& p = cloud[i];
        p.x = scan[i].x;
        p.y = scan[i].y;
        p.z = scan[i].z;
        p.intensity = scan[i].intensity;
        p.t = point_time[i];
      }
      cloud.width = scan.width;
      cloud.height = scan.height;
      cloud.is_dense = scan.is_dense;
      checkedPcdWrite(tmp, cloud);
    }
  });
}

void
loadPcdChecked(const std::string& path,
               double max_abs_coordinate,
               pcl::PointCloud<pcl::PointXYZI>& scan,
               std::vector<float>& point_time)
{
  const detail::PcdLayout layout = detail::checkPcdFile(path);
  const pcl::PCLPointCloud2 blob = detail::readPcdBody(path, layout);
  detail::blobToScan(blob, path, max_abs_coordinate, scan, point_time);
}

void
loadScanPcd(const std::string& path,
            pcl::PointCloud<pcl::PointXYZI>& scan,
            std::vector<float>& point_time)
{
  loadPcdChecked(path, kMaxScanCoordinate, scan, point_time);
}

void
loadCloudPcd(const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  pcl::PointCloud<pcl::PointXYZI> scan;
  std::vector<float> point_time;
  loadPcdChecked(path, kMaxCloudCoordinate, scan, point_time);
  pcl::copyPointCloud(scan, cloud);
}

template <typename PointT>
void
savePcdBinary(const std::string& path, const pcl::PointCloud<PointT>& cloud)
{
  if (cloud.empty())
    throw std::runtime_error("cannot write " + path + ": the cloud is empty");
  writeFileAtomically(path,
                      [&](const std::string& tmp) { checkedPcdWrite(tmp, cloud); });
}

template <typename PointT>
void
savePlyBinary(const std::string& path, const pcl::PointCloud<PointT>& cloud)
{
  if (cloud.empty())
    throw std::runtime_error("cannot write " + path + ": the cloud is empty");
  writeFileAtomically(path, [&](const std::string& tmp) {
    if (pcl::io::savePLYFileBinary(tmp, cloud) != 0)
      throw std::runtime_error("PCL could not write a binary PLY to " + tmp);
  });
}

#define PPI_INSTANTIATE_CLOUD_IO(T)                                                    \
  template void savePcdBinary<T>(const std::string&, const pcl::PointCloud<T>&);       \
  template void savePlyBinary<T>(const std::string&, const pcl::PointCloud<T>&);
PPI_INSTANTIATE_CLOUD_IO(pcl::PointXYZ)
PPI_INSTANTIATE_CLOUD_IO(pcl::PointXYZI)
PPI_INSTANTIATE_CLOUD_IO(pcl::PointNormal)
PPI_INSTANTIATE_CLOUD_IO(pcl::PointXYZINormal)
#undef PPI_INSTANTIATE_CLOUD_IO

} // namespace io
} // namespace pcl_penalty_icp
