// TargetGrid against brute force after inserts and erases (k nearest within reach,
// k = 1, the ball, radius search), and VoxelHashMap's erase.
#include <pcl_penalty_icp/mapper/target_grid.h>
#include <pcl_penalty_icp/mapper/voxel_hash_map.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace mp = pcl_penalty_icp::mapper;

namespace {

struct Filed
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud{new pcl::PointCloud<pcl::PointXYZ>};
  std::vector<char> live;
};

// The k nearest live points within `reach` (and the ball when `ball_r2` >= 0).
std::vector<std::pair<float, std::size_t>>
bruteForce(const Filed& f,
           const Eigen::Vector3f& q,
           int k,
           float reach,
           const Eigen::Vector3f& ball_c = Eigen::Vector3f::Zero(),
           float ball_r2 = -1.f)
{
  std::vector<std::pair<float, std::size_t>> all;
  for (std::size_t i = 0; i < f.cloud->size(); ++i) {
    if (!f.live[i])
      continue;
    const Eigen::Vector3f p = (*f.cloud)[i].getVector3fMap();
    if (ball_r2 >= 0.f && (p - ball_c).squaredNorm() > ball_r2)
      continue;
    const float d = (p - q).squaredNorm();
    if (d <= reach * reach)
      all.emplace_back(d, i);
  }
  std::sort(all.begin(), all.end());
  if (static_cast<int>(all.size()) > k)
    all.resize(k);
  return all;
}

class TargetGridTest : public ::testing::TestWithParam<double>
{
};

TEST_P(TargetGridTest, MatchesBruteForceAfterInsertsAndErases)
{
  const double cell = GetParam();
  const float reach = 1.0f;
  Filed f;
  mp::TargetGrid grid(f.cloud, cell, reach);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-6.f, 6.f);
  // A wavy surface plus clutter: cells with many points and cells with one.
  for (int i = 0; i < 4000; ++i) {
    const float x = u(rng), y = u(rng);
    const float z = i % 5 == 0 ? u(rng) : 0.3f * std::sin(x) * std::cos(y);
    f.cloud->push_back(pcl::PointXYZ(x, y, z));
    f.live.push_back(1);
    grid.insert(static_cast<std::uint32_t>(i), f.cloud->back().getVector3fMap());
  }
  // Erase a third, including every point of a corner (emptied cells are released).
  for (std::size_t i = 0; i < f.cloud->size(); ++i) {
    const Eigen::Vector3f p = (*f.cloud)[i].getVector3fMap();
    if (i % 3 == 0 || (p.x() > 3.f && p.y() > 3.f)) {
      ASSERT_TRUE(grid.erase(static_cast<std::uint32_t>(i), p));
      f.live[i] = 0;
    }
  }
  EXPECT_FALSE(grid.erase(0, (*f.cloud)[0].getVector3fMap())); // already gone
  EXPECT_EQ(grid.size(),
            static_cast<std::size_t>(std::count(f.live.begin(), f.live.end(), 1)));
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3f p(u(rng), u(rng), 0.5f * u(rng) / 6.f);
    // k nearest within a reach longer than the grid's (the Gaussians' query)
    const int k = 12;
    std::size_t nn[k];
    float d2[k];
    grid.knnSearchWithin(p, k, 1.5f, nn, d2);
    const auto want = bruteForce(f, p, k, 1.5f);
    for (int j = 0; j < k; ++j) {
      if (j < static_cast<int>(want.size())) {
        EXPECT_FLOAT_EQ(d2[j], want[j].first) << "query " << q << " rank " << j;
      } else {
        EXPECT_EQ(nn[j], mp::TargetGrid::npos);
        EXPECT_TRUE(std::isinf(d2[j]));
      }
    }
    // k = 1 (the correspondences) within the grid's reach
    std::size_t one;
    float one_d2;
    grid.knnSearch(p.data(), 1, 1, &one, &one_d2);
    const auto want1 = bruteForce(f, p, 1, reach);
    if (want1.empty()) {
      EXPECT_EQ(one, mp::TargetGrid::npos);
    } else {
      EXPECT_FLOAT_EQ(one_d2, want1[0].first);
    }
  }
}

TEST_P(TargetGridTest, BallRestrictsTheAnswers)
{
  Filed f;
  mp::TargetGrid grid(f.cloud, GetParam(), 1.0);
  // A line of points along x every 0.1 m; the ball keeps x <= 2.
  for (int i = 0; i < 60; ++i) {
    f.cloud->push_back(pcl::PointXYZ(0.1f * i, 0.f, 0.f));
    f.live.push_back(1);
    grid.insert(static_cast<std::uint32_t>(i), f.cloud->back().getVector3fMap());
  }
  const Eigen::Vector3f centre(0.f, 0.f, 0.f);
  grid.setBall(centre, 2.0f);
  for (float x = 1.5f; x < 3.5f; x += 0.07f) {
    const Eigen::Vector3f q(x, 0.05f, 0.f);
    std::size_t nn[3];
    float d2[3];
    grid.knnSearch(q.data(), 1, 3, nn, d2);
    const auto want = bruteForce(f, q, 3, 1.0f, centre, 4.0f);
    for (std::size_t j = 0; j < 3; ++j)
      if (j < want.size()) {
        EXPECT_FLOAT_EQ(d2[j], want[j].first) << "x " << x; // ties in either order
      } else {
        EXPECT_EQ(nn[j], mp::TargetGrid::npos) << "x " << x;
      }
    std::size_t one;
    float one_d2;
    grid.knnSearch(q.data(), 1, 1, &one, &one_d2);
    if (want.empty()) {
      EXPECT_EQ(one, mp::TargetGrid::npos) << "x " << x;
    } else {
      EXPECT_FLOAT_EQ(one_d2, want[0].first) << "x " << x;
      EXPECT_LE((*f.cloud)[one].x, 2.0f + 1e-6f);
    }
    pcl::Indices idx;
    std::vector<float> rd2;
    const int n = grid.radiusSearch(
        pcl::PointXYZ(q.x(), q.y(), q.z()), 0.25f, 0, true, idx, rd2);
    for (int j = 0; j < n; ++j)
      EXPECT_LE((*f.cloud)[idx[j]].x, 2.0f + 1e-6f);
    EXPECT_TRUE(std::is_sorted(rd2.begin(), rd2.end()));
  }
  // Without the ball the far points are found again.
  grid.setBall(centre, 0.f);
  const Eigen::Vector3f far(5.0f, 0.f, 0.f);
  std::size_t one;
  float one_d2;
  grid.knnSearch(far.data(), 1, 1, &one, &one_d2);
  EXPECT_EQ(one, 50u);
}

INSTANTIATE_TEST_SUITE_P(CellSizes, TargetGridTest, ::testing::Values(0.5, 1.0, 2.0));

TEST(TargetGrid, NonFiniteQueryAndEmptyGridFindNothing)
{
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  mp::TargetGrid grid(cloud, 2.0, 1.0);
  const float q[3] = {0.f, 0.f, 0.f};
  std::size_t nn;
  float d2;
  grid.knnSearch(q, 1, 1, &nn, &d2);
  EXPECT_EQ(nn, mp::TargetGrid::npos);
  cloud->push_back(pcl::PointXYZ(0.f, 0.f, 0.f));
  grid.insert(0, cloud->back().getVector3fMap());
  const float bad[3] = {NAN, 0.f, 0.f};
  grid.knnSearch(bad, 1, 1, &nn, &d2);
  EXPECT_EQ(nn, mp::TargetGrid::npos);
  EXPECT_THROW(mp::TargetGrid(cloud, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(mp::TargetGrid(cloud, 1.0, NAN), std::invalid_argument);
}

TEST(VoxelHashMap, EraseKeepsEveryOtherKeyFindable)
{
  // Keys that collide a lot (a dense block), erased in a scattered order.
  std::vector<std::uint64_t> keys;
  for (int x = 0; x < 40; ++x)
    for (int y = 0; y < 40; ++y)
      keys.push_back(mp::voxelKey(x, y, 0));
  mp::VoxelHashMap map;
  const auto key_of = [&](std::uint32_t v) { return keys[v]; };
  for (std::uint32_t v = 0; v < keys.size(); ++v)
    map.set(keys[v], v, key_of);
  std::vector<char> gone(keys.size(), 0);
  for (std::uint32_t v = 0; v < keys.size(); v += 3) {
    EXPECT_EQ(map.erase(keys[v], key_of), v);
    gone[v] = 1;
  }
  EXPECT_EQ(map.erase(keys[0], key_of), mp::VoxelHashMap::kNone);
  for (std::uint32_t v = 0; v < keys.size(); ++v)
    EXPECT_EQ(map.find(keys[v], key_of), gone[v] ? mp::VoxelHashMap::kNone : v);
  EXPECT_EQ(map.size(),
            keys.size()
                - static_cast<std::size_t>(std::count(gone.begin(), gone.end(), 1)));
}

} // namespace
