/**
 * \file parallelism.h
 * \brief One parallelism setting for the registration: a thread count and the smallest
 *        jobs worth waking threads for, passed in by the caller.
 */
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pcl_penalty_icp {

namespace detail {

/** \brief Default of Parallelism::min_points_for_threads_gaussians. Fewer points are
 * done on one thread: waking a second one can cost a scheduler time slice on a loaded
 * machine (~5 ms), more than ~4k points take (~3.5 us each for k = 20). */
constexpr std::ptrdiff_t kParallelGaussians = 4096;

} // namespace detail

/** \brief How many OpenMP threads the registration uses, and from which job size.
 *
 * Each parallel stage (target Gaussians, correspondence search, normal-equation sums)
 * opens its region with `num_threads(ompThreads())` only when its job reaches the
 * stage's minimum; smaller jobs run on the calling thread. A parallel region costs a
 * thread wake-up, which on a loaded machine can take a scheduler time slice (measured
 * ~5 ms per region, 2 cores, load 5), so the minima are where threads start to pay
 * off on 2 cores at a normal load.
 *
 * Results do not depend on these values: every stage splits its work into fixed blocks
 * whose results are merged in block order, whatever thread computed them. */
struct Parallelism
{
  /** \brief Largest accepted thread count (validate()). */
  static constexpr int kMaxThreads = 1024;
  /** \brief Largest accepted minimum job size (validate()): a larger one is most likely
   * a negative number converted to std::size_t. */
  static constexpr std::size_t kMaxMinimum = std::size_t(1) << 40;

  /** \brief OpenMP threads per parallel region; 0: OpenMP's default
   * (omp_get_max_threads(), i.e. OMP_NUM_THREADS or the cores); 1: serial. */
  int threads = 0;
  /** \brief Points whose Gaussians are computed in parallel from this many on. */
  std::size_t min_points_for_threads_gaussians
      = static_cast<std::size_t>(detail::kParallelGaussians);
  /** \brief Source points whose nearest neighbours are searched in parallel from this
   * many on (~0.5 us per k = 1 query; 2048 pay off on 2 cores). A per-query PCL search
   * method (BatchSearch::expensiveQueries()) is always searched in parallel. */
  std::size_t min_points_for_threads_search = 2048;
  /** \brief Correspondences summed into the normal equations in parallel from this
   * many on (a few thousand take ~1 ms, less than a wake-up on a loaded machine). */
  std::size_t min_pairs_for_threads_accumulation = 32768;

  /** \brief Throws std::invalid_argument unless 0 <= threads <= kMaxThreads and every
   * minimum is at most kMaxMinimum. */
  void
  validate() const
  {
    if (threads < 0 || threads > kMaxThreads)
      throw std::invalid_argument(
          "pcl_penalty_icp::Parallelism: threads must be in [0, "
          + std::to_string(kMaxThreads) + "], got " + std::to_string(threads));
    for (const std::size_t m : {min_points_for_threads_gaussians,
                                min_points_for_threads_search,
                                min_pairs_for_threads_accumulation})
      if (m > kMaxMinimum)
        throw std::invalid_argument(
            "pcl_penalty_icp::Parallelism: a minimum job size of " + std::to_string(m)
            + " is absurd (more than 2^40; a negative value converted?)");
  }

  /** \brief The thread count for `num_threads(...)`: `threads`, or OpenMP's default
   * when 0 (1 without OpenMP). */
  int
  ompThreads() const
  {
    if (threads > 0)
      return threads;
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
  }
};

} // namespace pcl_penalty_icp
