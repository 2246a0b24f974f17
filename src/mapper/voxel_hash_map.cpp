#include <pcl_penalty_icp/mapper/voxel_hash_map.h>

#include <algorithm>
#include <cmath>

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

VoxelHashMap::VoxelHashMap(double max_load, std::size_t first_slots)
: max_load_(std::clamp(std::isfinite(max_load) ? max_load : 0.8, 0.1, 0.9))
, first_slots_(16)
{
  while (first_slots_ < first_slots && first_slots_ < (std::size_t(1) << 31))
    first_slots_ *= 2;
}

std::uint32_t
VoxelHashMap::tagOf(std::uint64_t key)
{
  return static_cast<std::uint32_t>(mix(key) >> 32);
}

void
VoxelHashMap::grow()
{
  const std::size_t n = slots_.empty() ? first_slots_ : slots_.size() * 2;
  std::vector<std::uint64_t> old(n, kEmptySlot);
  old.swap(slots_);
  mask_ = n - 1;
  grow_at_ = static_cast<std::size_t>(static_cast<double>(n) * max_load_);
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

ShardedVoxelHashMap::ShardedVoxelHashMap()
{
  static_assert(kShards == 64, "shardOf takes the top 6 bits");
  shards_.reserve(kShards);
  for (std::size_t i = 0; i < kShards; ++i)
    shards_.emplace_back(0.5 + 0.3 * static_cast<double>(i) / (kShards - 1), 128);
}

std::size_t
ShardedVoxelHashMap::memoryBytes() const
{
  std::size_t bytes = shards_.capacity() * sizeof(VoxelHashMap);
  for (const VoxelHashMap& m : shards_)
    bytes += m.memoryBytes();
  return bytes;
}

} // namespace mapper
} // namespace pcl_penalty_icp
