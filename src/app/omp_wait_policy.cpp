#include <pcl_penalty_icp/app/omp_wait_policy.h>

#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <unistd.h>

namespace pcl_penalty_icp {
namespace app {

void
passiveOmpWaitByDefault(char** argv)
{
  if (argv == nullptr || argv[0] == nullptr)
    return;
  // Any setting of how idle threads wait is the user's choice: the standard one, and
  // libgomp's and LLVM libomp's own.
  for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "KMP_BLOCKTIME"})
    if (std::getenv(name) != nullptr)
      return;
  // valgrind preloads its vgpreload_*.so; an exec would run the program outside it.
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload != nullptr && std::strstr(preload, "vgpreload") != nullptr)
    return;
  if (::setenv("OMP_WAIT_POLICY", "PASSIVE", 1) != 0)
    return;
  ::execv("/proc/self/exe", argv);
  ::unsetenv("OMP_WAIT_POLICY"); // exec failed (no /proc): libgomp's default stays
}

} // namespace app
} // namespace pcl_penalty_icp
