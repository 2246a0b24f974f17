#pragma once

#include <pcl_penalty_icp/omp_exception.h>

namespace pcl_penalty_icp {

template <typename PointSource, typename PointTarget, typename Scalar>
typename CorrespondenceEstimationOMP<PointSource, PointTarget, Scalar>::Search::ConstPtr
CorrespondenceEstimationOMP<PointSource, PointTarget, Scalar>::targetSearch()
{
  if (given_ && given_->getInputCloud() == target_)
    return given_;
  if (force_no_recompute_ && tree_ && tree_->getInputCloud() == target_) {
    using Wrapped = SearchMethodBatch<PointTarget, pcl::search::KdTree<PointTarget>>;
    return pcl::make_shared<const Wrapped>(tree_, target_);
  }
  if (!own_ || own_->getInputCloud() != target_)
    own_ = pcl::make_shared<const BatchKdTree<PointTarget>>(target_);
  return own_;
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
CorrespondenceEstimationOMP<PointSource, PointTarget, Scalar>::determineCorrespondences(
    pcl::Correspondences& correspondences, double max_distance)
{
  // PCLBase only: the pcl tree is not needed (a later reciprocal search still builds
  // it, as target_cloud_updated_ stays set).
  if (!target_ || !pcl::PCLBase<PointSource>::initCompute())
    return;
  const typename Search::ConstPtr search = targetSearch();
  const double max_dist_sqr = max_distance * max_distance;
  const auto n = static_cast<std::ptrdiff_t>(indices_->size());
  std::vector<pcl::Correspondence> found(n);
  std::vector<char> ok(n, 0);
  const std::ptrdiff_t block = 256;
  // Threads only when the search is long enough (~0.5 us per batched k = 1 query) to
  // pay for waking them: on a heavily loaded machine a parallel region can cost a
  // scheduler time slice (~5 ms per region, 2 cores, load 5). From 2048 queries they
  // pay off on 2 cores at a normal load: the mapper's ~4500-point scans against a
  // 80k-300k point cut map take ~35 ms per scan with two threads, ~50 ms serial. A
  // per-query search method is ~6x slower and always runs in parallel.
  const bool parallel = search->expensiveQueries() || n >= 2048;
  OmpExceptionGuard guard;
#pragma omp parallel if (parallel)
  {
    std::vector<float> xyz;
    std::vector<std::ptrdiff_t> row;
    std::vector<std::size_t> nn;
    std::vector<float> d2;
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t b = 0; b < n; b += block) {
      guard.run([&] {
        const std::ptrdiff_t end = std::min(n, b + block);
        xyz.clear();
        row.clear();
        for (std::ptrdiff_t i = b; i < end; ++i) {
          const PointSource& ps = (*input_)[(*indices_)[i]];
          if (!std::isfinite(ps.x) || !std::isfinite(ps.y) || !std::isfinite(ps.z))
            continue;
          xyz.insert(xyz.end(), {ps.x, ps.y, ps.z});
          row.push_back(i);
        }
        nn.resize(row.size());
        d2.resize(row.size());
        search->knnSearch(xyz.data(), row.size(), 1, nn.data(), d2.data());
        for (std::size_t r = 0; r < row.size(); ++r) {
          if (nn[r] == Search::npos || d2[r] > max_dist_sqr)
            continue;
          const std::ptrdiff_t i = row[r];
          found[i] = pcl::Correspondence(
              (*indices_)[i], static_cast<pcl::index_t>(nn[r]), d2[r]);
          ok[i] = 1;
        }
      });
    }
  }
  guard.rethrow();
  correspondences.clear();
  correspondences.reserve(n);
  for (std::ptrdiff_t i = 0; i < n; ++i)
    if (ok[i])
      correspondences.push_back(found[i]);
  deinitCompute();
}

} // namespace pcl_penalty_icp
