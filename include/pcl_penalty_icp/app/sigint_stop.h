/**
 * \file sigint_stop.h
 * \brief Ctrl-C as a stop request: the mapping ends after the current scan and keeps
 *        its work instead of the process dying with nothing written.
 */
#pragma once

#include <atomic>
#include <csignal>

namespace pcl_penalty_icp {
namespace app {

/** \brief Installs a SIGINT handler for its lifetime (the previous one is restored
 * after) that sets flag(); pass `&flag()` as RunOptions::stop. One at a time: the flag
 * is process-wide, as the signal is. */
class SigintStop
{
public:
  SigintStop();
  ~SigintStop();
  SigintStop(const SigintStop&) = delete;
  SigintStop& operator=(const SigintStop&) = delete;

  /** \brief True once SIGINT arrived. */
  const std::atomic<bool>& flag() const;

private:
  void (*previous_)(int) = SIG_DFL;
};

} // namespace app
} // namespace pcl_penalty_icp
