/**
 * \file cut_map_tree.h
 * \brief The cut map's kd-tree: one BatchKdTree (FLANN) over the cut map, handed to
 *        PenaltyIterativeClosestPoint::setTargetSearch and queried by the map's
 *        Gaussian refresh, plus single-point searches for other callers.
 *
 * Why not pcl::search::KdTree: `pcl::KdTreeFLANN::nearestKSearch` opens an OpenMP
 * region (FLANN with all cores) and allocates per query, about three times the search
 * itself on the cut map; the batch tree answers a block of points per FLANN call.
 */
#pragma once

#include <pcl_penalty_icp/search/batch_kd_tree.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

class CutMapTree
{
public:
  using Ptr = pcl::shared_ptr<CutMapTree>;
  using ConstPtr = pcl::shared_ptr<const CutMapTree>;
  using BatchTree = BatchKdTree<pcl::PointXYZ>;
  using PointCloudConstPtr = pcl::PointCloud<pcl::PointXYZ>::ConstPtr;

  /** \brief Builds the batch tree over the finite points of `cloud` (or of its
   * `indices`); results are cloud indices. */
  void setInputCloud(const PointCloudConstPtr& cloud,
                     const pcl::IndicesConstPtr& indices = pcl::IndicesConstPtr());

  /** \brief The cloud of the last setInputCloud (null before). */
  const PointCloudConstPtr&
  getInputCloud() const
  {
    return input_;
  }

  /** \brief The k nearest points, sorted by distance; returns how many (0 for a
   * non-finite query). */
  int nearestKSearch(const pcl::PointXYZ& point,
                     int k,
                     pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const;

  /** \brief Points within `radius` (inclusive, sorted by distance; at most max_nn
   * nearest when max_nn > 0); returns how many. */
  int radiusSearch(const pcl::PointXYZ& point,
                   double radius,
                   pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances,
                   unsigned int max_nn = 0) const;

  /** \brief The batch tree of the input cloud (null before setInputCloud). */
  const BatchTree::ConstPtr&
  batchTree() const
  {
    return batch_;
  }

  /** \brief Points in the tree. */
  std::size_t
  size() const
  {
    return batch_ ? batch_->size() : 0;
  }

private:
  PointCloudConstPtr input_;
  BatchTree::ConstPtr batch_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
