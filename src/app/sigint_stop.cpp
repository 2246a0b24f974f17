#include <pcl_penalty_icp/app/sigint_stop.h>

namespace pcl_penalty_icp {
namespace app {

namespace {

// A signal handler may only touch lock-free atomics.
static_assert(std::atomic<bool>::is_always_lock_free, "SIGINT flag must be lock-free");
std::atomic<bool> g_sigint{false};

extern "C" void
onSigint(int)
{
  g_sigint.store(true);
}

} // namespace

SigintStop::SigintStop()
{
  g_sigint.store(false);
  previous_ = std::signal(SIGINT, onSigint);
}

SigintStop::~SigintStop()
{
  std::signal(SIGINT, previous_ == SIG_ERR ? SIG_DFL : previous_);
}

const std::atomic<bool>&
SigintStop::flag() const
{
  return g_sigint;
}

} // namespace app
} // namespace pcl_penalty_icp
