/**
 * \file omp_wait_policy.h
 * \brief The programs' OpenMP threads wait passively (they sleep between parallel
 *        regions instead of spinning), unless the environment says otherwise.
 *
 * libgomp's default lets an idle thread spin for a while before it sleeps. The mapper
 * runs dozens of short parallel regions per scan with serial work in between, so the
 * spinning thread takes the core that another process (or, on a loaded machine, the
 * mapper's own next region) needs. libgomp reads `OMP_WAIT_POLICY` once, when it is
 * loaded, before `main`: the only way for a program to choose it is to run itself
 * again with the variable set. README, "Threads wait passively", has the
 * measurements.
 */
#pragma once

namespace pcl_penalty_icp {
namespace app {

/** \brief Call first in `main`, before any thread starts. When the environment says
 * nothing of how idle threads wait, sets `OMP_WAIT_POLICY=PASSIVE` and replaces the
 * process by the same program with the same arguments (`execv` of /proc/self/exe: same
 * pid, signals and open files). Does nothing when `OMP_WAIT_POLICY`, `GOMP_SPINCOUNT`
 * (libgomp) or `KMP_BLOCKTIME` (LLVM libomp) is set, which is the user's choice (e.g.
 * `GOMP_SPINCOUNT=300000`, libgomp's default), or under valgrind (whose tool the new
 * image would leave); when the exec fails the program goes on with the runtime's
 * default. */
void passiveOmpWaitByDefault(char** argv);

} // namespace app
} // namespace pcl_penalty_icp
