/**
 * \file omp_exception.h
 * \brief Carries an exception out of an OpenMP parallel region. An exception that
 *        leaves a region's structured block calls std::terminate, so every region's
 *        work runs through OmpExceptionGuard::run and the region's caller rethrows
 *        after the region ends.
 */
#pragma once

#include <atomic>
#include <exception>
#include <mutex>

namespace pcl_penalty_icp {

/** \brief Captures the first exception thrown by the work of a parallel region.
 *
 * \code
 * OmpExceptionGuard guard;
 * #pragma omp parallel for
 * for (int i = 0; i < n; ++i)
 *   guard.run([&] { work(i); });
 * guard.rethrow();
 * \endcode
 *
 * Once an exception is captured, later calls of run() skip their work (the region
 * still ends normally: every thread reaches its barriers). */
class OmpExceptionGuard
{
public:
  OmpExceptionGuard() = default;
  OmpExceptionGuard(const OmpExceptionGuard&) = delete;
  OmpExceptionGuard& operator=(const OmpExceptionGuard&) = delete;

  /** \brief Calls `work()`; an exception it throws is kept, not propagated. */
  template <typename Work>
  void
  run(Work&& work) noexcept
  {
    if (failed_.load(std::memory_order_relaxed))
      return;
    try {
      work();
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!first_)
        first_ = std::current_exception();
      failed_.store(true, std::memory_order_relaxed);
    }
  }

  /** \brief True once a call of run() threw. */
  bool
  failed() const
  {
    return failed_.load(std::memory_order_relaxed);
  }

  /** \brief Outside the region: rethrows the first captured exception, if any. */
  void
  rethrow() const
  {
    if (first_)
      std::rethrow_exception(first_);
  }

private:
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  std::exception_ptr first_;
};

} // namespace pcl_penalty_icp
