#include <pcl_penalty_icp/mapper/scan_stack.h>

#include <stdexcept>
#include <string>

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
  Scan s{{}, T_map_scan, npos};
  s.points.reserve(scan.size() / stride_ + 1);
  for (std::size_t i = 0; i < scan.size(); i += stride_)
    s.points.push_back(scan[i]);
  scans_.push_back(std::move(s));
}

void
ScanStack::add(const Mapper& mapper)
{
  if (mapper.poseCount() == 0)
    return;
  // The pose is read in cloud() (a smoothed trajectory changes until the end).
  add(mapper.lastScan(), Eigen::Isometry3d::Identity());
  scans_.back().index = mapper.poseCount() - 1;
}

pcl::PointCloud<pcl::PointXYZ>
ScanStack::cloud(const std::vector<io::StampedPose>& trajectory) const
{
  pcl::PointCloud<pcl::PointXYZ> out;
  for (const Scan& s : scans_) {
    if (s.index != npos && s.index >= trajectory.size())
      throw std::invalid_argument("ScanStack::cloud: a scan was added at pose "
                                  + std::to_string(s.index) + " of a trajectory of "
                                  + std::to_string(trajectory.size()) + " poses");
    const Eigen::Isometry3f T
        = (s.index == npos ? s.pose : trajectory[s.index].pose).cast<float>();
    for (const auto& q : s.points) {
      const Eigen::Vector3f p = T * q.getVector3fMap();
      out.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    }
  }
  return out;
}

} // namespace mapper
} // namespace pcl_penalty_icp
