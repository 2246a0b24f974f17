#include <pcl_penalty_icp/search/flann_kd_tree.h>

#include <flann/flann.hpp>

#include <cmath>
#include <limits>

namespace pcl_penalty_icp {

struct FlannKdTree::Index
{
  ::flann::Index<::flann::L2_Simple<float>> index;
};

FlannKdTree::FlannKdTree(std::vector<float> xyz)
: xyz_(std::move(xyz))
{
  if (size() == 0)
    return;
  index_.reset(new Index{{::flann::Matrix<float>(xyz_.data(), size(), 3),
                          ::flann::KDTreeSingleIndexParams(15)}});
  index_->index.buildIndex();
}

FlannKdTree::~FlannKdTree() = default;

void
FlannKdTree::knnSearch(const float* xyz,
                       std::size_t n,
                       std::size_t k,
                       std::size_t stride,
                       std::size_t* indices,
                       float* sqr_distances) const
{
  if (!index_ || n == 0 || k == 0)
    return;
  ::flann::SearchParams params(-1, 0.0f, true); // exact, like pcl::KdTreeFLANN
  params.cores = 1;                             // callers parallelise over blocks
  const ::flann::Matrix<float> q(const_cast<float*>(xyz), n, 3);
  ::flann::Matrix<std::size_t> im(indices, n, k, stride * sizeof(std::size_t));
  ::flann::Matrix<float> dm(sqr_distances, n, k, stride * sizeof(float));
  index_->index.knnSearch(q, im, dm, k, params);
}

std::size_t
FlannKdTree::radiusSearch(const float* xyz,
                          float sqr_radius,
                          std::size_t max_nn,
                          bool sorted,
                          std::vector<std::size_t>& indices,
                          std::vector<float>& sqr_distances) const
{
  indices.clear();
  sqr_distances.clear();
  if (!index_)
    return 0;
  ::flann::SearchParams params(-1, 0.0f, sorted);
  params.cores = 1;
  params.max_neighbors = max_nn > 0 ? static_cast<int>(max_nn) : -1;
  std::vector<std::vector<std::size_t>> im(1);
  std::vector<std::vector<float>> dm(1);
  const ::flann::Matrix<float> q(const_cast<float*>(xyz), 1, 3);
  // FLANN keeps d < radius: one ulp more makes the radius inclusive.
  index_->index.radiusSearch(
      q,
      im,
      dm,
      std::nextafter(sqr_radius, std::numeric_limits<float>::infinity()),
      params);
  indices.swap(im[0]);
  sqr_distances.swap(dm[0]);
  return indices.size();
}

} // namespace pcl_penalty_icp
