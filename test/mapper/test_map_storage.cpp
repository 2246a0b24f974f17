// The map's growing storage: MapArray (blocks that never move),
// ShardedVoxelHashMap (shards that double one at a time) against std containers, and
// SpareBuffer (a contiguous vector's next buffer, prepared ahead).
#include <pcl_penalty_icp/mapper/map_array.h>
#include <pcl_penalty_icp/mapper/spare_buffer.h>
#include <pcl_penalty_icp/mapper/voxel_hash_map.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <unordered_map>
#include <vector>

namespace mp = pcl_penalty_icp::mapper;

namespace {

TEST(MapArray, GrowsByBlocksWithoutMovingElements)
{
  mp::MapArray<std::uint32_t> a;
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(a.memoryBytes(), 0u);
  a.push_back(7);
  const std::uint32_t* first = &a[0];
  const std::size_t n = 3 * mp::MapArray<std::uint32_t>::kBlock + 5;
  for (std::uint32_t i = 1; i < n; ++i)
    a.push_back(7 + 3 * i);
  ASSERT_EQ(a.size(), n);
  // The first element never moved: growing copied nothing (a std::vector would have
  // reallocated about 20 times).
  EXPECT_EQ(&a[0], first);
  for (std::uint32_t i = 0; i < n; ++i)
    ASSERT_EQ(a[i], 7 + 3 * i) << i;
  // Four blocks (and the block table), not a doubled capacity.
  EXPECT_GE(a.memoryBytes(), 4 * mp::MapArray<std::uint32_t>::kBlock * 4);
  EXPECT_LT(a.memoryBytes(), 4 * mp::MapArray<std::uint32_t>::kBlock * 4 + 1024);
  std::uint32_t expected = 7;
  std::size_t visited = 0;
  a.forEach([&](std::uint32_t v) {
    EXPECT_EQ(v, expected);
    expected += 3;
    ++visited;
  });
  EXPECT_EQ(visited, n);
}

TEST(MapArray, ResizeGrowsWithTheValueAndShrinksFromTheEnd)
{
  mp::MapArray<int> a;
  a.resize(mp::MapArray<int>::kBlock + 10, -1);
  EXPECT_EQ(a.size(), mp::MapArray<int>::kBlock + 10);
  EXPECT_EQ(a[0], -1);
  EXPECT_EQ(a[mp::MapArray<int>::kBlock + 9], -1);
  a[3] = 4;
  a.resize(5);
  EXPECT_EQ(a.size(), 5u);
  EXPECT_EQ(a[3], 4);
  EXPECT_LT(a.memoryBytes(),
            mp::MapArray<int>::kBlock * sizeof(int) + 1024); // one block
  a.push_back(9);
  EXPECT_EQ(a[5], 9);
  const mp::MapArray<int> copy = a;
  EXPECT_EQ(copy.size(), 6u);
  EXPECT_EQ(copy[3], 4);
}

TEST(SpareBuffer, PreparesTheNextBufferAheadAndMovesTheVectorIntoIt)
{
  std::vector<double> v;
  v.reserve(10000);
  mp::SpareBuffer<std::vector<double>> spare;
  for (int i = 0; i < 7000; ++i)
    v.push_back(0.5 * i);
  spare.prepare(v, 4000); // 70% full: nothing yet
  EXPECT_EQ(spare.memoryBytes(), 0u);
  for (int i = 7000; i < 8000; ++i)
    v.push_back(0.5 * i);
  const std::size_t next = 10000 + 5000 + 1024; // 1.5x + 1024
  for (int call = 0; call < 4; ++call) // 4000 elements a call: all of it after 4
    spare.prepare(v, 4000);
  EXPECT_EQ(spare.memoryBytes(), next * sizeof(double));
  spare.reserveFor(v, 1); // room left: nothing moves
  EXPECT_EQ(v.capacity(), 10000u);
  while (v.size() < v.capacity())
    v.push_back(0.5 * static_cast<double>(v.size()));
  spare.reserveFor(v, 1); // full: v moves into the prepared buffer
  EXPECT_EQ(v.capacity(), next);
  EXPECT_EQ(spare.memoryBytes(), 0u); // the spare was used, not a new reserve
  ASSERT_EQ(v.size(), 10000u);
  for (std::size_t i = 0; i < v.size(); ++i)
    ASSERT_EQ(v[i], 0.5 * static_cast<double>(i)) << i;
}

TEST(SpareBuffer, WithoutPreparationGrowsLikeAVector)
{
  std::vector<int> v(100, 3);
  v.shrink_to_fit();
  mp::SpareBuffer<std::vector<int>> spare;
  spare.reserveFor(v, 5000); // more than 1.5x: exactly what is needed
  EXPECT_GE(v.capacity(), 5100u);
  EXPECT_EQ(v.size(), 100u);
  EXPECT_EQ(v[99], 3);
  EXPECT_EQ(spare.memoryBytes(), 0u);
}

std::size_t
slotsOf(const mp::ShardedVoxelHashMap& m)
{
  std::size_t s = 0;
  for (const mp::VoxelHashMap& shard : m.shards())
    s += shard.slotCount();
  return s;
}

TEST(ShardedVoxelHashMap, AgreesWithUnorderedMapOverSetsOverwritesAndErases)
{
  // Keys of a dense block of voxels (many shards, colliding home slots), values
  // naming them; random sets, overwrites and erases.
  std::vector<std::uint64_t> keys;
  for (int x = -60; x < 60; ++x)
    for (int y = -60; y < 60; ++y)
      for (int z = 0; z < 8; ++z)
        keys.push_back(mp::voxelKey(x, y, z));
  // A value v names keys[v % keys.size()], so overwrites can carry other values.
  const auto key_of = [&](std::uint32_t v) { return keys[v % keys.size()]; };
  mp::ShardedVoxelHashMap map;
  std::unordered_map<std::uint64_t, std::uint32_t> ref;
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::size_t> pick(0, keys.size() - 1);
  for (int op = 0; op < 400000; ++op) {
    const std::size_t i = pick(rng);
    const std::uint64_t key = keys[i];
    if (rng() % 4 == 0) {
      const auto it = ref.find(key);
      const std::uint32_t expected
          = it == ref.end() ? mp::VoxelHashMap::kNone : it->second;
      ASSERT_EQ(map.erase(key, key_of), expected);
      ref.erase(key);
    } else {
      const auto v = static_cast<std::uint32_t>(i + keys.size() * (rng() % 3));
      map.set(key, v, key_of);
      ref[key] = v;
    }
  }
  EXPECT_EQ(map.size(), ref.size());
  for (const std::uint64_t key : keys) {
    const auto it = ref.find(key);
    EXPECT_EQ(map.find(key, key_of),
              it == ref.end() ? mp::VoxelHashMap::kNone : it->second);
  }
}

TEST(ShardedVoxelHashMap, ShardsDoubleOneAtATimeAndSpreadOverTheMapsGrowth)
{
  // 600k voxels inserted in a raster order, like a map growing scan by scan.
  std::vector<std::uint64_t> keys;
  for (int x = 0; x < 300; ++x)
    for (int y = 0; y < 250; ++y)
      for (int z = 0; z < 8; ++z)
        keys.push_back(mp::voxelKey(x, y, z));
  const auto key_of = [&](std::uint32_t v) { return keys[v]; };
  mp::ShardedVoxelHashMap map;
  std::size_t slots = 0, largest_step = 0;
  std::vector<std::size_t> doublings_at; // inserts at which a shard doubled
  for (std::uint32_t v = 0; v < keys.size(); ++v) {
    map.set(keys[v], v, key_of);
    const std::size_t now = slotsOf(map);
    if (now != slots && slots >= 64 * 1024) {
      largest_step = std::max(largest_step, (now - slots) * 64 / slots);
      doublings_at.push_back(v);
    }
    slots = now;
  }
  EXPECT_EQ(map.size(), keys.size());
  // One insert never grew the table by more than about one shard's share (a single
  // table doubles: the step would be 64/64 of it).
  EXPECT_LE(largest_step, 3u);
  // While the map grows by 5% (a few scans of a large map), few shards double: the
  // staggered loads spread the 64 over growth by a factor of 1.6, about 7 per 5%.
  // Shards of one load, filled evenly by the hash, would all double within 1-2%.
  std::size_t most_in_window = 0;
  for (std::size_t a = 0, b = 0; b < doublings_at.size(); ++b) {
    while (doublings_at[b] * 100 > doublings_at[a] * 105)
      ++a;
    most_in_window = std::max(most_in_window, b - a + 1);
  }
  EXPECT_LE(most_in_window, 16u);
  // The loads stay between 0.25 and 0.8.
  for (const mp::VoxelHashMap& shard : map.shards()) {
    EXPECT_LE(shard.size() * 5, shard.slotCount() * 4);
    EXPECT_GE(shard.size() * 4, shard.slotCount());
  }
}

} // namespace
