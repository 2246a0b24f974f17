#pragma once

namespace pcl_penalty_icp {

template <typename PointT>
BatchKdTree<PointT>::BatchKdTree(const CloudConstPtr& cloud,
                                 const pcl::IndicesConstPtr& indices)
: cloud_(cloud)
{
  std::vector<float> xyz;
  if (cloud_) {
    const std::size_t n = indices ? indices->size() : cloud_->size();
    xyz.reserve(3 * n);
    ids_.reserve(n);
    bool identity = !indices;
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t i = indices ? static_cast<std::size_t>((*indices)[j]) : j;
      const PointT& p = (*cloud_)[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        identity = false;
        continue;
      }
      xyz.insert(xyz.end(), {p.x, p.y, p.z});
      ids_.push_back(i);
    }
    if (identity)
      ids_ = {};
  }
  tree_ = std::make_unique<FlannKdTree>(std::move(xyz));
}

template <typename PointT>
void
BatchKdTree<PointT>::knnSearch(const float* xyz,
                               std::size_t n,
                               int k,
                               std::size_t* indices,
                               float* sqr_distances) const
{
  const std::size_t kk = static_cast<std::size_t>(std::max(k, 0));
  std::fill(indices, indices + n * kk, npos);
  std::fill(
      sqr_distances, sqr_distances + n * kk, std::numeric_limits<float>::infinity());
  const std::size_t found_k = std::min(kk, size());
  if (n == 0 || found_k == 0)
    return;
  tree_->knnSearch(xyz, n, found_k, kk, indices, sqr_distances);
  if (!ids_.empty())
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t j = 0; j < found_k; ++j)
        indices[r * kk + j] = ids_[indices[r * kk + j]];
}

template <typename PointT>
int
BatchKdTree<PointT>::radiusSearch(const PointT& point,
                                  float sqr_radius,
                                  unsigned int max_nn,
                                  bool sorted,
                                  pcl::Indices& indices,
                                  std::vector<float>& sqr_distances) const
{
  indices.clear();
  sqr_distances.clear();
  if (!std::isfinite(point.x) || !std::isfinite(point.y) || !std::isfinite(point.z))
    return 0;
  const float q[3] = {point.x, point.y, point.z};
  std::vector<std::size_t> rows;
  tree_->radiusSearch(q, sqr_radius, max_nn, sorted, rows, sqr_distances);
  indices.resize(rows.size());
  for (std::size_t j = 0; j < rows.size(); ++j)
    indices[j] = static_cast<pcl::index_t>(ids_.empty() ? rows[j] : ids_[rows[j]]);
  return static_cast<int>(indices.size());
}

} // namespace pcl_penalty_icp
