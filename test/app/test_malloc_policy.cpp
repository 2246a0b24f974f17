// The programs' malloc policy: the environment's choice is kept; otherwise a block
// of a few MB comes from the heap (not mmap) and stays with the process once freed.
#include <pcl_penalty_icp/app/malloc_policy.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <string>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace app = pcl_penalty_icp::app;

namespace {

// Restores one environment variable at the end of a scope.
struct EnvGuard
{
  explicit EnvGuard(const char* name)
  : name_(name)
  {
    if (const char* v = std::getenv(name))
      old_ = v, had_ = true;
  }
  ~EnvGuard()
  {
    if (had_)
      setenv(name_, old_.c_str(), 1);
    else
      unsetenv(name_);
  }
  const char* name_;
  std::string old_;
  bool had_ = false;
};

TEST(MallocPolicy, TheEnvironmentsChoiceIsKept)
{
  {
    EnvGuard g("GLIBC_TUNABLES");
    setenv("GLIBC_TUNABLES", "glibc.malloc.trim_threshold=4096", 1);
    EXPECT_FALSE(app::keepFreedMemoryByDefault());
  }
  {
    EnvGuard g("MALLOC_TRIM_THRESHOLD_");
    setenv("MALLOC_TRIM_THRESHOLD_", "4096", 1);
    EXPECT_FALSE(app::keepFreedMemoryByDefault());
  }
}

#if defined(__GLIBC__)
TEST(MallocPolicy, FreedBlocksOfAFewMegabytesStayInTheHeap)
{
  EnvGuard a("GLIBC_TUNABLES"), b("MALLOC_MMAP_THRESHOLD_"),
      c("MALLOC_TRIM_THRESHOLD_"), d("MALLOC_TOP_PAD_");
  unsetenv("GLIBC_TUNABLES");
  unsetenv("MALLOC_MMAP_THRESHOLD_");
  unsetenv("MALLOC_TRIM_THRESHOLD_");
  unsetenv("MALLOC_TOP_PAD_");
  if (!app::keepFreedMemoryByDefault())
    GTEST_SKIP() << "the allocator refused mallopt (not glibc's: a sanitizer?)";
  const std::size_t n = 8u << 20; // 8 MB: mmap by glibc's default (128 kB threshold)
  const struct mallinfo2 before = mallinfo2();
  char* p = static_cast<char*>(std::malloc(n));
  ASSERT_NE(p, nullptr);
  std::memset(p, 1, n);
  const struct mallinfo2 during = mallinfo2();
  EXPECT_EQ(during.hblkhd, before.hblkhd) << "the block was mmapped";
  std::free(p);
  const struct mallinfo2 after = mallinfo2();
  // Freed, the block is the heap's free memory, not given back to the kernel.
  EXPECT_GE(after.fordblks, before.fordblks + n);
}
#endif

} // namespace
