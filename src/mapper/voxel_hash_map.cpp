#include <pcl_penalty_icp/mapper/voxel_hash_map.h>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

std::uint64_t
mix(std::uint64_t x)
{
  // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

} // namespace

std::uint64_t
voxelKey(std::int64_t ix, std::int64_t iy, std::int64_t iz)
{
  constexpr std::int64_t m = (1 << 21) - 1;
  return (static_cast<std::uint64_t>(ix & m) << 42)
         | (static_cast<std::uint64_t>(iy & m) << 21)
         | static_cast<std::uint64_t>(iz & m);
}

std::uint32_t
VoxelHashMap::tagOf(std::uint64_t key)
{
  return static_cast<std::uint32_t>(mix(key) >> 32);
}

void
VoxelHashMap::grow()
{
  const std::size_t n = slots_.empty() ? 1024 : slots_.size() * 2;
  std::vector<std::uint64_t> old(n, kEmptySlot);
  old.swap(slots_);
  mask_ = n - 1;
  shift_ = 32;
  while ((std::size_t(1) << (32 - shift_)) < n)
    --shift_;
  for (const std::uint64_t s : old) {
    if (s == kEmptySlot)
      continue;
    std::size_t i = static_cast<std::uint32_t>(s >> 32) >> shift_;
    while (slots_[i] != kEmptySlot)
      i = (i + 1) & mask_;
    slots_[i] = s;
  }
}

} // namespace mapper
} // namespace pcl_penalty_icp
