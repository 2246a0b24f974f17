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
 * probing, grows at load 0.8) in 8 bytes per slot: the value and a 32-bit tag of the
 * key's hash. The key itself is not stored: a tag match is confirmed with
 * `key_of(value)`, the key of the element a value names (e.g. the voxel of a point). */
class VoxelHashMap
{
public:
  static constexpr std::uint32_t kNone = 0xffffffffu;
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
    if ((size_ + 1) * 5 > slots_.size() * 4)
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
  std::size_t mask_ = 0;
  int shift_ = 32; ///< 32 - log2(number of slots)
};

} // namespace mapper
} // namespace pcl_penalty_icp
