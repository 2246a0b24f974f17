/**
 * \file cut_map_tree.h
 * \brief The cut map's kd-tree: a `pcl::search::KdTree<pcl::PointXYZ>` (so it plugs
 *        into `pcl::Registration::setSearchMethodTarget`) backed by a BatchKdTree
 *        (FLANN) instead of the base class's pcl::KdTreeFLANN.
 *
 * Why: `pcl::KdTreeFLANN::nearestKSearch` opens an OpenMP region (FLANN with all
 * cores) and allocates per query, about three times the search itself on the cut map.
 * PenaltyIterativeClosestPoint and LocalMap::updateGaussians take batchTree() and
 * query it a block of points per FLANN call; the single-point methods below serve
 * other callers (serial FLANN calls, thread-safe).
 */
#pragma once

#include <pcl_penalty_icp/batch_search_provider.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

class CutMapTree : public pcl::search::KdTree<pcl::PointXYZ>,
                   public BatchSearchProvider<pcl::PointXYZ>
{
public:
  using Ptr = pcl::shared_ptr<CutMapTree>;
  using ConstPtr = pcl::shared_ptr<const CutMapTree>;
  using Base = pcl::search::KdTree<pcl::PointXYZ>;
  using BatchTree = BatchKdTree<pcl::PointXYZ>;

  CutMapTree()
  : Base(true)
  {}

  /** \brief Builds the batch tree over the finite points of `cloud` (or of its
   * `indices`); results are cloud indices. */
  void setInputCloud(const PointCloudConstPtr& cloud,
                     const IndicesConstPtr& indices = IndicesConstPtr()) override;

  /** \brief The k nearest points, sorted by distance; returns how many (0 for a
   * non-finite query). */
  int nearestKSearch(const pcl::PointXYZ& point,
                     int k,
                     pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override;

  /** \brief Points within `radius` (inclusive; sorted when sorted results are on; at
   * most max_nn nearest when max_nn > 0); returns how many. */
  int radiusSearch(const pcl::PointXYZ& point,
                   double radius,
                   pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances,
                   unsigned int max_nn = 0) const override;

  /** \brief The batch tree of the input cloud (null before setInputCloud). */
  BatchTree::ConstPtr
  batchTree() const override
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
  BatchTree::ConstPtr batch_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
