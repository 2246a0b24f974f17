/**
 * \file malloc_policy.h
 * \brief The programs keep the memory they free for their next scan (glibc's malloc),
 *        unless the environment sets malloc's thresholds itself.
 *
 * A scan allocates the same few-megabyte buffers every time (the sweep, its deskewed
 * and filtered copies, the transformed points, per-thread scratch). By default glibc
 * serves such sizes by mmap or gives the freed top of the heap back to the kernel, so
 * every scan touches fresh pages again; on this project's 2-core machines a first
 * touch costs about 9 us per 4 kB page. README, "Freed memory is kept", has the
 * measurements.
 */
#pragma once

namespace pcl_penalty_icp {
namespace app {

/** \brief Call at the start of `main`. Unless the environment sets `GLIBC_TUNABLES`
 * (with a `glibc.malloc.` key), `MALLOC_MMAP_THRESHOLD_`, `MALLOC_TRIM_THRESHOLD_` or
 * `MALLOC_TOP_PAD_` (the user's choice), sets glibc's mmap threshold to its maximum
 * (32 MB: smaller blocks come from the heap) and its trim threshold to 1 GB (freed
 * heap memory below that stays with the process). Returns true when it set both; false
 * when the environment chose, or the allocator refused (not glibc's, e.g. under a
 * sanitizer or valgrind). The cost: the process keeps up to 1 GB of freed memory
 * instead of returning it. */
bool keepFreedMemoryByDefault();

} // namespace app
} // namespace pcl_penalty_icp
