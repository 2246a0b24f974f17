#include <pcl_penalty_icp/mapper/scan_stack.h>

#include <stdexcept>

namespace pcl_penalty_icp {
namespace mapper {

ScanStack::ScanStack(std::size_t stride)
: stride_(stride)
{
  if (stride_ == 0)
    throw std::invalid_argument("ScanStack: stride must be >= 1");
}

void
ScanStack::add(const pcl::PointCloud<pcl::PointXYZ>& scan,
               const Eigen::Isometry3d& T_map_scan)
{
  const Eigen::Isometry3f T = T_map_scan.cast<float>();
  for (std::size_t i = 0; i < scan.size(); i += stride_) {
    const Eigen::Vector3f p = T * scan[i].getVector3fMap();
    cloud_.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
}

void
ScanStack::add(const Mapper& mapper)
{
  if (!mapper.trajectory().empty())
    add(mapper.lastScan(), mapper.trajectory().back().pose);
}

} // namespace mapper
} // namespace pcl_penalty_icp
