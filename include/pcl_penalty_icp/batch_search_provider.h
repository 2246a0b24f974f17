/**
 * \file batch_search_provider.h
 * \brief Interface of a target search method that also holds a BatchKdTree.
 */
#pragma once

#include <pcl_penalty_icp/correspondence_estimation_omp.h>

namespace pcl_penalty_icp {

/** \brief Mixed into a `pcl::search::KdTree<PointT>` subclass that keeps a BatchKdTree
 * of its input cloud (e.g. mapper::CutMapTree). PenaltyIterativeClosestPoint, handed
 * such a tree with `setSearchMethodTarget(tree, true)`, finds it by dynamic_cast and
 * queries the batch tree a block of points at a time instead of the search method one
 * point at a time (same neighbours).
 *
 * \code
 * class MyTree : public pcl::search::KdTree<pcl::PointXYZ>,
 *                public pcl_penalty_icp::BatchSearchProvider<pcl::PointXYZ>
 * { ... };
 * \endcode */
template <typename PointT> class BatchSearchProvider
{
public:
  virtual ~BatchSearchProvider() = default;

  /** \brief The batch tree of the current input cloud (null when there is none). */
  virtual typename BatchKdTree<PointT>::ConstPtr batchTree() const = 0;
};

} // namespace pcl_penalty_icp
