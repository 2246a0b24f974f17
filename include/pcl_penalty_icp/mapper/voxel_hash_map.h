/**
 * \file voxel_hash_map.h
 * \brief The map's hash table: 64-bit voxel keys (packed integer cell coordinates) to
 *        32-bit indices, 8 bytes per slot.
 */
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief Packs integer voxel coordinates (21 bits each, signed) into one key. */
std::uint64_t voxelKey(std::int64_t ix, std::int64_t iy, std::int64_t iz);

/** \brief voxelKey of a cell. */
inline std::uint64_t
voxelKey(const Eigen::Vector3i& c)
{
  return voxelKey(c.x(), c.y(), c.z());
}

/** \brief The cell of edge `size` holding p (floor of p / size per axis). */
inline Eigen::Vector3i
voxelCell(const Eigen::Vector3f& p, double size)
{
  return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / size)),
                         static_cast<int>(std::floor(p.y() / size)),
                         static_cast<int>(std::floor(p.z() / size)));
}

/** \brief Open-addressing hash map from 64-bit voxel keys to 32-bit values (linear
 * probing, doubles once its load would pass `max_load`, 0.8 by default) in 8 bytes
 * per slot: the value and a 32-bit tag of the key's hash. The key itself is not
 * stored: a tag match is confirmed with `key_of(value)`, the key of the element a
 * value names (e.g. the voxel of a point). */
class VoxelHashMap
{
public:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  /** \brief An empty map that doubles before its load passes `max_load`, clamped to
   * [0.1, 0.9]; its first table has `first_slots` slots (rounded up to a power of
   * two, at least 16). */
  explicit VoxelHashMap(double max_load = 0.8, std::size_t first_slots = 1024);
  /** \brief The value stored for `key`, or kNone. */
  template <typename KeyOf>
  std::uint32_t
  find(std::uint64_t key, const KeyOf& key_of) const
  {
    if (slots_.empty())
      return kNone;
    const std::uint32_t tag = tagOf(key);
    for (std::size_t i = tag >> shift_;; i = (i + 1) & mask_) {
      const std::uint64_t s = slots_[i];
      if (s == kEmptySlot)
        return kNone;
      const auto value = static_cast<std::uint32_t>(s);
      if (static_cast<std::uint32_t>(s >> 32) == tag && key_of(value) == key)
        return value;
    }
  }
  /** \brief Sets key -> value (inserting or overwriting); value != kNone. */
  template <typename KeyOf>
  void
  set(std::uint64_t key, std::uint32_t value, const KeyOf& key_of)
  {
    if (size_ + 1 > grow_at_)
      grow();
    const std::uint32_t tag = tagOf(key);
    for (std::size_t i = tag >> shift_;; i = (i + 1) & mask_) {
      const std::uint64_t s = slots_[i];
      if (s == kEmptySlot) {
        ++size_;
        slots_[i] = slotOf(tag, value);
        return;
      }
      if (static_cast<std::uint32_t>(s >> 32) == tag
          && key_of(static_cast<std::uint32_t>(s)) == key) {
        slots_[i] = slotOf(tag, value);
        return;
      }
    }
  }
  /** \brief Removes `key`; returns its value, or kNone when absent. Backward-shift
   * deletion: the entries after it in its probe run move up, so lookups never need a
   * tombstone and the table never degrades. */
  template <typename KeyOf>
  std::uint32_t
  erase(std::uint64_t key, const KeyOf& key_of)
  {
    if (slots_.empty())
      return kNone;
    const std::uint32_t tag = tagOf(key);
    std::size_t i = tag >> shift_;
    for (;; i = (i + 1) & mask_) {
      const std::uint64_t s = slots_[i];
      if (s == kEmptySlot)
        return kNone;
      if (static_cast<std::uint32_t>(s >> 32) == tag
          && key_of(static_cast<std::uint32_t>(s)) == key)
        break;
    }
    const auto value = static_cast<std::uint32_t>(slots_[i]);
    // Move up every later entry of the run whose home slot is not in (hole, j].
    for (std::size_t j = (i + 1) & mask_;; j = (j + 1) & mask_) {
      const std::uint64_t s = slots_[j];
      if (s == kEmptySlot)
        break;
      const std::size_t home = static_cast<std::uint32_t>(s >> 32) >> shift_;
      const bool stays = i <= j ? (i < home && home <= j) : (i < home || home <= j);
      if (!stays) {
        slots_[i] = s;
        i = j;
      }
    }
    slots_[i] = kEmptySlot;
    --size_;
    return value;
  }
  std::size_t
  size() const
  {
    return size_;
  }
  std::size_t
  memoryBytes() const
  {
    return slots_.capacity() * sizeof(std::uint64_t);
  }
  /** \brief Slots of the table (0 before the first set). */
  std::size_t
  slotCount() const
  {
    return slots_.size();
  }

private:
  static constexpr std::uint64_t kEmptySlot = ~std::uint64_t(0);
  static std::uint32_t tagOf(std::uint64_t key);
  static std::uint64_t
  slotOf(std::uint32_t tag, std::uint32_t value)
  {
    return (std::uint64_t(tag) << 32) | value;
  }
  /// Doubles the table; slots are placed by the top bits of their tag, so no key is
  /// needed to move them.
  void grow();
  std::vector<std::uint64_t> slots_;
  std::size_t size_ = 0;
  std::size_t grow_at_ = 0; ///< the size past which the table doubles
  double max_load_;
  std::size_t first_slots_;
  std::size_t mask_ = 0;
  int shift_ = 32; ///< 32 - log2(number of slots)
};

/** \brief A VoxelHashMap split into kShards tables by the key, each growing on its
 * own at a load between 0.5 and 0.8 (shard i at 0.5 + 0.3 i / (kShards - 1)).
 *
 * Why: the map's voxel table holds millions of keys, and one doubling rehashes all of
 * them into memory not touched before (2 M slots: 42 ms in one scan's insert, mini).
 * Split, a doubling rehashes one shard, and the staggered loads spread the shards'
 * doublings over each doubling of the map instead of bunching them into one scan (with
 * one load for all, the shards, filled evenly by the hash, would all double within a
 * few scans). Costs about 1.3x the slots of a single table at load 0.8; each shard
 * starts at 128 slots (64 kB in all). */
class ShardedVoxelHashMap
{
public:
  static constexpr std::uint32_t kNone = VoxelHashMap::kNone;
  static constexpr std::size_t kShards = 64;

  ShardedVoxelHashMap();

  template <typename KeyOf>
  std::uint32_t
  find(std::uint64_t key, const KeyOf& key_of) const
  {
    return shards_[shardOf(key)].find(key, key_of);
  }
  template <typename KeyOf>
  void
  set(std::uint64_t key, std::uint32_t value, const KeyOf& key_of)
  {
    VoxelHashMap& m = shards_[shardOf(key)];
    const std::size_t before = m.size();
    m.set(key, value, key_of);
    size_ += m.size() - before;
  }
  template <typename KeyOf>
  std::uint32_t
  erase(std::uint64_t key, const KeyOf& key_of)
  {
    const std::uint32_t v = shards_[shardOf(key)].erase(key, key_of);
    if (v != kNone)
      --size_;
    return v;
  }
  std::size_t
  size() const
  {
    return size_;
  }
  std::size_t memoryBytes() const;
  /** \brief The shards' tables, to check how they grow. */
  const std::vector<VoxelHashMap>&
  shards() const
  {
    return shards_;
  }

private:
  /// Multiplicative hashing of the key: independent of the splitmix tag that places
  /// a key within its shard.
  static std::size_t
  shardOf(std::uint64_t key)
  {
    return static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ULL) >> 58);
  }
  std::vector<VoxelHashMap> shards_;
  std::size_t size_ = 0;
};

} // namespace mapper
} // namespace pcl_penalty_icp
