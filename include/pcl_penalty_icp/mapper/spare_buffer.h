/**
 * \file spare_buffer.h
 * \brief A vector's next, larger buffer, touched a slice at a time before the vector
 *        needs it.
 */
#pragma once

#include <algorithm>
#include <cstddef>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief The next buffer of a std::vector that must stay contiguous and grows
 * without a known bound (the incremental cut map's cloud and Gaussians, which the ICP
 * reads in place), prepared ahead: prepare() touches a slice of it per call, and
 * reserveFor() moves the vector into it once the vector is full.
 *
 * Why: on this project's 2-core machines a page touched for the first time costs
 * about 9 us, so a vector's reallocation costs more in page faults than in copying
 * (25 MB of cut map on mini: 50-116 ms in one scan, against about 5 ms for the copy
 * into memory already touched). Spread over the scans before the growth, the faults
 * cost each of them a slice. Values are copied, never changed: the results are the
 * same as a plain reserve's. */
template <typename Vec> class SpareBuffer
{
public:
  /** \brief Once `v` is past 75% of its capacity, touches up to `max_elements` more of
   * a buffer of 1.5x its capacity. */
  void
  prepare(const Vec& v, std::size_t max_elements)
  {
    if (v.capacity() == 0 || v.size() * 4 < v.capacity() * 3)
      return;
    const std::size_t target = grown(v.capacity());
    if (spare_.capacity() < target) {
      Vec().swap(spare_);
      spare_.reserve(target);
    }
    if (spare_.size() < target)
      spare_.resize(
          std::min(target, spare_.size() + std::max<std::size_t>(max_elements, 1)));
  }
  /** \brief Room in `v` for `extra` more elements: moves `v` into the spare buffer
   * when that is large enough, else reserves as a vector grows (1.5x). */
  void
  reserveFor(Vec& v, std::size_t extra)
  {
    const std::size_t need = v.size() + extra;
    if (need <= v.capacity())
      return;
    if (spare_.capacity() < need) {
      v.reserve(std::max(need, grown(v.capacity())));
      return;
    }
    if (spare_.size() < v.size())
      spare_.resize(v.size());
    std::copy(v.begin(), v.end(), spare_.begin());
    spare_.resize(v.size());
    v.swap(spare_);
    Vec().swap(spare_); // the old buffer
  }
  /** \brief Bytes the spare buffer allocated (reserved, not all touched). */
  std::size_t
  memoryBytes() const
  {
    return spare_.capacity() * sizeof(typename Vec::value_type);
  }

private:
  static std::size_t
  grown(std::size_t capacity)
  {
    return capacity + capacity / 2 + 1024;
  }
  Vec spare_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
