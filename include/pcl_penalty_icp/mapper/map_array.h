/**
 * \file map_array.h
 * \brief The storage of the map's per-point and per-registration-point arrays: blocks
 *        of 4096 elements, so that growing the map never moves what it holds.
 */
#pragma once

#include <cstddef>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief An array that grows by whole blocks of kBlock elements instead of by
 * reallocation; element i is in block i >> kBlockBits.
 *
 * Why: the map grows without bound, and a std::vector that outgrows its capacity
 * copies every element into memory the process has not touched yet. On the 2-core
 * machines of this project a page touched for the first time costs about 9 us (45 MB:
 * 100 ms), so each reallocation of the map's points (mini: 4.7 M) cost one scan 30-125
 * ms of `insert`: O(map) work in a mapper whose cost per scan must not grow with the
 * map. A block is reserved once and never moved, so growing costs the new elements
 * only. Blocks are small (48 kB of points) so that a small map stays small. Not
 * boost::container::deque: with its indexing the epsilon test's chain walks made the
 * update 0.9 ms slower per scan (mini median 6.2 -> 7.1 ms); here an index is two
 * loads, a shift and a mask. */
template <typename T> class MapArray
{
public:
  static constexpr std::size_t kBlockBits = 12;
  static constexpr std::size_t kBlock = std::size_t(1) << kBlockBits;

  std::size_t
  size() const
  {
    return size_;
  }
  bool
  empty() const
  {
    return size_ == 0;
  }
  T&
  operator[](std::size_t i)
  {
    return blocks_[i >> kBlockBits][i & (kBlock - 1)];
  }
  const T&
  operator[](std::size_t i) const
  {
    return blocks_[i >> kBlockBits][i & (kBlock - 1)];
  }
  void
  push_back(const T& value)
  {
    if (blocks_.empty() || blocks_.back().size() == kBlock) {
      blocks_.emplace_back();
      blocks_.back().reserve(kBlock);
    }
    blocks_.back().push_back(value);
    ++size_;
  }
  /** \brief Grows with copies of `value`, or drops the last elements. */
  void
  resize(std::size_t n, const T& value = T())
  {
    while (size_ < n)
      push_back(value);
    while (size_ > n) {
      blocks_.back().pop_back();
      if (blocks_.back().empty())
        blocks_.pop_back();
      --size_;
    }
  }
  /** \brief Calls f(element) for every element, in order. */
  template <typename F>
  void
  forEach(F&& f) const
  {
    for (const std::vector<T>& b : blocks_)
      for (const T& v : b)
        f(v);
  }
  /** \brief Bytes allocated (whole blocks and the block table). */
  std::size_t
  memoryBytes() const
  {
    return blocks_.size() * kBlock * sizeof(T)
           + blocks_.capacity() * sizeof(std::vector<T>);
  }

private:
  std::vector<std::vector<T>> blocks_;
  std::size_t size_ = 0;
};

} // namespace mapper
} // namespace pcl_penalty_icp
