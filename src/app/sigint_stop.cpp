#include <pcl_penalty_icp/app/sigint_stop.h>

namespace pcl_penalty_icp {
namespace app {

namespace {

// A signal handler may only touch lock-free atomics.
static_assert(std::atomic<bool>::is_always_lock_free, "stop flag must be lock-free");
static_assert(std::atomic<int>::is_always_lock_free, "signal number must be lock-free");
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

extern "C" void
onStopSignal(int sig)
{
  g_signal.store(sig);
  g_stop.store(true);
}

} // namespace

SigintStop::SigintStop()
{
  g_stop.store(false);
  g_signal.store(0);
  previous_int_ = std::signal(SIGINT, onStopSignal);
  previous_term_ = std::signal(SIGTERM, onStopSignal);
}

SigintStop::~SigintStop()
{
  std::signal(SIGINT, previous_int_ == SIG_ERR ? SIG_DFL : previous_int_);
  std::signal(SIGTERM, previous_term_ == SIG_ERR ? SIG_DFL : previous_term_);
}

const std::atomic<bool>&
SigintStop::flag() const
{
  return g_stop;
}

int
SigintStop::signal() const
{
  return g_signal.load();
}

} // namespace app
} // namespace pcl_penalty_icp
