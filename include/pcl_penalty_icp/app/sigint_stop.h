/**
 * \file sigint_stop.h
 * \brief Ctrl-C (SIGINT) and SIGTERM as a stop request: the mapping ends after the
 *        current scan and keeps its work instead of the process dying with nothing
 *        written. A service manager or `kill` sends SIGTERM; both mean "stop now,
 *        keep what you have".
 */
#pragma once

#include <atomic>
#include <csignal>

namespace pcl_penalty_icp {
namespace app {

/** \brief Installs SIGINT and SIGTERM handlers for its lifetime (the previous ones are
 * restored after) that set flag(); pass `&flag()` as RunOptions::stop. One at a
 * time: the flag is process-wide, as the signals are. */
class SigintStop
{
public:
  SigintStop();
  ~SigintStop();
  SigintStop(const SigintStop&) = delete;
  SigintStop& operator=(const SigintStop&) = delete;

  /** \brief True once SIGINT or SIGTERM arrived. */
  const std::atomic<bool>& flag() const;

  /** \brief The signal that arrived last (SIGINT or SIGTERM), 0 before any. */
  int signal() const;

private:
  void (*previous_int_)(int) = SIG_DFL;
  void (*previous_term_)(int) = SIG_DFL;
};

} // namespace app
} // namespace pcl_penalty_icp
