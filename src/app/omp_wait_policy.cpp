#include <pcl_penalty_icp/app/omp_wait_policy.h>

#include <cstdlib>
#include <cstring>
#include <unistd.h>

namespace pcl_penalty_icp {
namespace app {

void
passiveOmpWaitByDefault(char** argv)
{
  if (argv == nullptr || argv[0] == nullptr || std::getenv("OMP_WAIT_POLICY") != nullptr)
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
