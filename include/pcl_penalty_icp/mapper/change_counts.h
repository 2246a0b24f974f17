/**
 * \file change_counts.h
 * \brief How many registration points were added in each change cell of the map: the
 *        measure of how much a Gaussian's neighbourhood grew since it was computed.
 */
#pragma once

#include <pcl_penalty_icp/mapper/voxel_hash_map.h>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief Counts of registration points per cube cell of edge `cell_size`. With cells
 * twice the Gaussian radius a Gaussian's ball touches at most eight of them, so
 * around() reads eight counts whatever the map size. */
class ChangeCounts
{
public:
  explicit ChangeCounts(double cell_size);

  /** \brief Counts a new registration point at p in its cell. */
  void add(const Eigen::Vector3f& p);

  /** \brief Registration points ever added in the cells a ball of half a cell around
   * p can reach. */
  std::uint32_t around(const Eigen::Vector3f& p) const;

  std::size_t memoryBytes() const;

private:
  struct Cell
  {
    Eigen::Vector3i coord;
    std::uint32_t count;
  };
  double cell_size_;
  std::vector<Cell> cells_;
  VoxelHashMap index_; ///< cell coordinate -> index in cells_
};

} // namespace mapper
} // namespace pcl_penalty_icp
