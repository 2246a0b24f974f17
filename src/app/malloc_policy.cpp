#include <pcl_penalty_icp/app/malloc_policy.h>

#include <cstdlib>
#include <cstring>
#include <initializer_list>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace pcl_penalty_icp {
namespace app {

bool
keepFreedMemoryByDefault()
{
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc."))
    return false;
  for (const char* name :
       {"MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_TOP_PAD_"})
    if (std::getenv(name))
      return false;
#if defined(__GLIBC__)
  // Fixing either threshold also turns off glibc's dynamic mmap threshold, so both
  // are set: the mmap threshold alone still trims, the trim threshold alone mmaps.
  const bool mmap_set = mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024) == 1;
  const bool trim_set = mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024) == 1;
  return mmap_set && trim_set;
#else
  return false;
#endif
}

} // namespace app
} // namespace pcl_penalty_icp
