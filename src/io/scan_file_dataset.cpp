#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/scan_file_dataset.h>

namespace pcl_penalty_icp {
namespace io {

void
ScanFileDataset::loadScan(std::size_t i,
                          pcl::PointCloud<pcl::PointXYZI>& scan,
                          std::vector<float>& point_time) const
{
  if (format_ == ScanFormat::Pcd)
    loadScanPcd(scan_files_[i], scan, point_time);
  else
    loadScanFile(scan_files_[i], scan, point_time);
}

} // namespace io
} // namespace pcl_penalty_icp
