/**
 * \file batch_kd_tree.h
 * \brief A BatchSearch over the finite points of a cloud, backed by one FlannKdTree.
 */
#pragma once

#include <pcl_penalty_icp/search/batch_search.h>
#include <pcl_penalty_icp/search/flann_kd_tree.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace pcl_penalty_icp {

/** \brief A FlannKdTree over the finite points of a cloud, answering in cloud indices.
 *
 * pcl::KdTreeFLANN::nearestKSearch pays several allocations and an OpenMP region per
 * query (~2-3 us for k = 1 on a 6k-point tree); one FLANN call for a block of queries
 * pays them once. */
template <typename PointT> class BatchKdTree : public BatchSearch<PointT>
{
public:
  using Ptr = pcl::shared_ptr<BatchKdTree<PointT>>;
  using ConstPtr = pcl::shared_ptr<const BatchKdTree<PointT>>;
  using CloudConstPtr = typename BatchSearch<PointT>::CloudConstPtr;
  using BatchSearch<PointT>::npos;

  /** \brief Builds the tree over the finite points of `cloud`, or of its `indices`
   * when given (results are still cloud indices). */
  explicit BatchKdTree(const CloudConstPtr& cloud,
                       const pcl::IndicesConstPtr& indices = pcl::IndicesConstPtr());

  const CloudConstPtr&
  getInputCloud() const override
  {
    return cloud_;
  }

  /** \brief Finite points in the tree. */
  std::size_t
  size() const
  {
    return tree_->size();
  }

  void knnSearch(const float* xyz,
                 std::size_t n,
                 int k,
                 std::size_t* indices,
                 float* sqr_distances) const override;

  int radiusSearch(const PointT& point,
                   float sqr_radius,
                   unsigned int max_nn,
                   bool sorted,
                   pcl::Indices& indices,
                   std::vector<float>& sqr_distances) const override;

private:
  CloudConstPtr cloud_;
  std::vector<std::size_t> ids_; ///< tree row -> cloud index; empty: identity
  std::unique_ptr<FlannKdTree> tree_;
};

} // namespace pcl_penalty_icp

#include <pcl_penalty_icp/search/impl/batch_kd_tree.hpp>
