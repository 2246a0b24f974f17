/**
 * \file reserve_gently.h
 * \brief Growth of the map's vectors (private to the mapper library).
 */
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {
namespace detail {

/** \brief Reserves room for `extra` more elements growing by 1.25x instead of the
 * library's 2x: the map is the program's memory. */
template <typename T, typename Alloc>
void
reserveGently(std::vector<T, Alloc>& v, std::size_t extra)
{
  if (v.size() + extra > v.capacity())
    v.reserve(std::max(v.size() + extra, v.capacity() + v.capacity() / 4 + 1024));
}

} // namespace detail
} // namespace mapper
} // namespace pcl_penalty_icp
