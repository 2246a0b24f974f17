// Test helper for test_omp_wait_policy: calls passiveOmpWaitByDefault, then prints its
// pid, its arguments, OMP_WAIT_POLICY as the environment has it and as the OpenMP
// runtime read it (omp_display_env), and exits with status 7.
#include <pcl_penalty_icp/app/omp_wait_policy.h>

#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <unistd.h>

int
main(int argc, char** argv)
{
  pcl_penalty_icp::app::passiveOmpWaitByDefault(argv);
  std::printf("main pid=%d\n", static_cast<int>(::getpid()));
  for (int i = 1; i < argc; ++i)
    std::printf("arg[%d]=%s\n", i, argv[i]);
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  std::printf("env OMP_WAIT_POLICY=%s\n", policy != nullptr ? policy : "(unset)");
  std::fflush(stdout);
  omp_display_env(1); // the runtime's settings, on stderr
  return 7;
}
