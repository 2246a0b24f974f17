#include <pcl_penalty_icp/mapper/cut_map_tree.h>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace mapper {

void
CutMapTree::setInputCloud(const PointCloudConstPtr& cloud,
                          const pcl::IndicesConstPtr& indices)
{
  input_ = cloud;
  batch_.reset();
  if (cloud)
    batch_ = pcl::make_shared<const BatchTree>(cloud, indices);
}

int
CutMapTree::nearestKSearch(const pcl::PointXYZ& point,
                           int k,
                           pcl::Indices& k_indices,
                           std::vector<float>& k_sqr_distances) const
{
  k_indices.clear();
  k_sqr_distances.clear();
  if (!batch_ || k <= 0 || !std::isfinite(point.x) || !std::isfinite(point.y)
      || !std::isfinite(point.z))
    return 0;
  const auto found = static_cast<int>(std::min<std::size_t>(k, batch_->size()));
  if (found == 0)
    return 0;
  thread_local std::vector<std::size_t> rows;
  rows.resize(found);
  k_sqr_distances.resize(found);
  const float q[3] = {point.x, point.y, point.z};
  batch_->knnSearch(q, 1, found, rows.data(), k_sqr_distances.data());
  k_indices.resize(found);
  for (int j = 0; j < found; ++j)
    k_indices[j] = static_cast<pcl::index_t>(rows[j]);
  return found;
}

int
CutMapTree::radiusSearch(const pcl::PointXYZ& point,
                         double radius,
                         pcl::Indices& k_indices,
                         std::vector<float>& k_sqr_distances,
                         unsigned int max_nn) const
{
  if (!batch_) {
    k_indices.clear();
    k_sqr_distances.clear();
    return 0;
  }
  return batch_->radiusSearch(point,
                              static_cast<float>(radius * radius),
                              max_nn,
                              true,
                              k_indices,
                              k_sqr_distances);
}

} // namespace mapper
} // namespace pcl_penalty_icp
