/**
 * \file flann_kd_tree.h
 * \brief A FLANN single kd-tree over packed x, y, z coordinates, queried many points
 *        per call.
 */
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

namespace pcl_penalty_icp {

/** \brief A FLANN single kd-tree (the index pcl::KdTreeFLANN builds: leaf size 15,
 * exact search) over `xyz` (x, y, z consecutive), queried many points at a time.
 *
 * Both searches are serial and const, so callers run blocks of queries on several
 * threads. */
class FlannKdTree
{
public:
  explicit FlannKdTree(std::vector<float> xyz);
  ~FlannKdTree();
  FlannKdTree(const FlannKdTree&) = delete;
  FlannKdTree& operator=(const FlannKdTree&) = delete;

  /** \brief Points in the tree. */
  std::size_t
  size() const
  {
    return xyz_.size() / 3;
  }

  /** \brief The k <= size() nearest points (tree rows) of `n` queries, closest first,
   * in rows of `stride` >= k entries of `indices` / `sqr_distances`. */
  void knnSearch(const float* xyz,
                 std::size_t n,
                 std::size_t k,
                 std::size_t stride,
                 std::size_t* indices,
                 float* sqr_distances) const;

  /** \brief The tree rows within sqrt(`sqr_radius`) of one query (inclusive), at most
   * `max_nn` (0: all) nearest ones, closest first when `sorted`; returns how many. */
  std::size_t radiusSearch(const float* xyz,
                           float sqr_radius,
                           std::size_t max_nn,
                           bool sorted,
                           std::vector<std::size_t>& indices,
                           std::vector<float>& sqr_distances) const;

private:
  struct Index;
  std::vector<float> xyz_;
  std::unique_ptr<Index> index_;
};

} // namespace pcl_penalty_icp
