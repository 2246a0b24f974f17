#include <pcl_penalty_icp/mapper/scan_filter.h>

#include <pcl/filters/voxel_grid.h>

#include <cmath>

namespace pcl_penalty_icp {
namespace mapper {

FilteredScan
filterScan(const pcl::PointCloud<pcl::PointXYZI>::ConstPtr& scan,
           const MapperConfig& config)
{
  FilteredScan out;
  out.full = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  out.voxel = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  if (!scan)
    return out;
  out.raw_points = scan->size();
  const double r0 = config.min_range * config.min_range;
  const double r1 = config.max_range * config.max_range;
  out.full->reserve(scan->size());
  for (const auto& p : *scan) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      ++out.non_finite;
      continue;
    }
    const double d2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    if (d2 < r0 || d2 > r1)
      continue;
    out.full->push_back(pcl::PointXYZ(p.x, p.y, p.z));
  }
  out.full->width = static_cast<std::uint32_t>(out.full->size());
  out.full->height = 1;
  out.full->is_dense = true;
  if (!out.full->empty()) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    const float leaf = static_cast<float>(config.voxel_leaf);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setInputCloud(out.full);
    grid.filter(*out.voxel);
  }
  return out;
}

} // namespace mapper
} // namespace pcl_penalty_icp
