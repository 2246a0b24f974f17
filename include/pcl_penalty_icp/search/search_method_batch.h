/**
 * \file search_method_batch.h
 * \brief A BatchSearch over a PCL search method (pcl::search::KdTree, pcl::KdTreeFLANN,
 *        ...), queried one point at a time.
 */
#pragma once

#include <pcl_penalty_icp/search/batch_search.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace pcl_penalty_icp {

/** \brief Answers the BatchSearch queries with a caller's PCL search method, one
 * nearestKSearch per query point. This keeps a tree handed over with
 * `setSearchMethodTarget(tree, true)` (and its point representation) in charge of the
 * neighbours, as pcl::IterativeClosestPoint would use it.
 *
 * \tparam SearchT anything with PCL's `nearestKSearch(point, k, indices,
 * sqr_distances)` and `radiusSearch(point, radius, indices, sqr_distances, max_nn)`. */
template <typename PointT, typename SearchT>
class SearchMethodBatch : public BatchSearch<PointT>
{
public:
  using CloudConstPtr = typename BatchSearch<PointT>::CloudConstPtr;
  using SearchConstPtr = pcl::shared_ptr<const SearchT>;
  using BatchSearch<PointT>::npos;

  /** \brief Queries `search`, built on `cloud`; the caller keeps it unchanged while
   * this object is used. */
  SearchMethodBatch(SearchConstPtr search, CloudConstPtr cloud)
  : search_(std::move(search))
  , cloud_(std::move(cloud))
  {}

  const CloudConstPtr&
  getInputCloud() const override
  {
    return cloud_;
  }

  void
  knnSearch(const float* xyz,
            std::size_t n,
            int k,
            std::size_t* indices,
            float* sqr_distances) const override
  {
    const std::size_t kk = static_cast<std::size_t>(std::max(k, 0));
    std::fill(indices, indices + n * kk, npos);
    std::fill(
        sqr_distances, sqr_distances + n * kk, std::numeric_limits<float>::infinity());
    if (kk == 0 || !search_)
      return;
    pcl::Indices nn;
    std::vector<float> d2;
    PointT p;
    for (std::size_t r = 0; r < n; ++r) {
      p.x = xyz[3 * r];
      p.y = xyz[3 * r + 1];
      p.z = xyz[3 * r + 2];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        continue;
      const int found = search_->nearestKSearch(p, k, nn, d2);
      for (int j = 0; j < std::min(found, k); ++j) {
        indices[r * kk + j] = static_cast<std::size_t>(nn[j]);
        sqr_distances[r * kk + j] = d2[j];
      }
    }
  }

  int
  radiusSearch(const PointT& point,
               float sqr_radius,
               unsigned int max_nn,
               bool /*sorted: the search method's own setting*/,
               pcl::Indices& indices,
               std::vector<float>& sqr_distances) const override
  {
    indices.clear();
    sqr_distances.clear();
    if (!search_ || !std::isfinite(point.x) || !std::isfinite(point.y)
        || !std::isfinite(point.z))
      return 0;
    return search_->radiusSearch(point,
                                 std::sqrt(static_cast<double>(sqr_radius)),
                                 indices,
                                 sqr_distances,
                                 max_nn);
  }

  bool
  expensiveQueries() const override
  {
    return true;
  }

private:
  SearchConstPtr search_;
  CloudConstPtr cloud_;
};

} // namespace pcl_penalty_icp
