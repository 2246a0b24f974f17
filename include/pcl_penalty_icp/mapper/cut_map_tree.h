/**
 * \file cut_map_tree.h
 * \brief The cut map's kd-tree: a `pcl::search::KdTree<pcl::PointXYZ>` (so it plugs
 *        into `pcl::Registration::setSearchMethodTarget`) whose tree is a compact
 *        static kd-tree instead of FLANN.
 *
 * Why not FLANN: `pcl::KdTreeFLANN::nearestKSearch` hands each single query to
 * `flann::NNIndex::knnSearch`, which opens an OpenMP parallel region per call; on the
 * mapper's cut map that overhead (team set-up, futexes) measured about three times the
 * search itself. Here a query is a plain recursive descent over points stored in leaf
 * order (16 bytes each), thread-safe and allocation-free for k = 1.
 */
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

class CutMapTree : public pcl::search::KdTree<pcl::PointXYZ>
{
public:
  using Ptr = pcl::shared_ptr<CutMapTree>;
  using ConstPtr = pcl::shared_ptr<const CutMapTree>;
  using Base = pcl::search::KdTree<pcl::PointXYZ>;

  CutMapTree()
  : Base(true)
  {}

  /** \brief Builds the tree over the finite points of `cloud` (or of its `indices`). */
  void setInputCloud(const PointCloudConstPtr& cloud,
                     const IndicesConstPtr& indices = IndicesConstPtr()) override;

  /** \brief The k nearest points, sorted by distance; returns how many. */
  int nearestKSearch(const pcl::PointXYZ& point,
                     int k,
                     pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override;

  /** \brief Points within `radius` (sorted when sorted results are on; at most max_nn
   * nearest when max_nn > 0); returns how many. */
  int radiusSearch(const pcl::PointXYZ& point,
                   double radius,
                   pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances,
                   unsigned int max_nn = 0) const override;

  /** \brief The at most k nearest points closer than sqrt(max_sqr_distance), sorted;
   * returns how many. */
  int nearestWithin(const Eigen::Vector3f& q,
                    int k,
                    float max_sqr_distance,
                    pcl::Indices& k_indices,
                    std::vector<float>& k_sqr_distances) const;

  /** \brief Points in the tree. */
  std::size_t
  size() const
  {
    return items_.size();
  }

private:
  struct Item
  {
    float p[3];
    std::uint32_t index; ///< in the input cloud
  };
  struct Node
  {
    float split = 0.f;
    std::int32_t axis = -1;  ///< -1: leaf
    std::uint32_t begin = 0; ///< leaf: items [begin, end)
    std::uint32_t end = 0;
    std::uint32_t right = 0; ///< inner node: index of the right child (left is next)
  };
  struct Heap;
  void
  build(std::uint32_t begin, std::uint32_t end, Eigen::Vector3f lo, Eigen::Vector3f hi);
  void search(std::uint32_t node, const float* q, Heap& heap) const;
  void searchRadius(std::uint32_t node,
                    const float* q,
                    float r2,
                    pcl::Indices& out,
                    std::vector<float>& d2) const;

  std::vector<Item> items_;
  std::vector<Node> nodes_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
