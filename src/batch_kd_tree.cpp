#include <pcl_penalty_icp/correspondence_estimation_omp.h>

#include <flann/flann.hpp>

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

} // namespace pcl_penalty_icp
