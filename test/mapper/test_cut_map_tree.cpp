// CutMapTree against brute force: k nearest, radius search, subsets, the batch tree.
#include <pcl_penalty_icp/mapper/cut_map_tree.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace mp = pcl_penalty_icp::mapper;

namespace {

TEST(CutMapTree, MatchesBruteForce)
{
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-20.f, 20.f);
  for (int i = 0; i < 5000; ++i)
    cloud->push_back(pcl::PointXYZ(u(rng), u(rng), 0.1f * u(rng)));
  cloud->push_back(pcl::PointXYZ(NAN, 0, 0));
  mp::CutMapTree tree;
  tree.setInputCloud(cloud);
  EXPECT_EQ(tree.size(), 5000u);
  EXPECT_EQ(tree.getInputCloud(), cloud);
  pcl::Indices idx;
  std::vector<float> d2;
  for (int q = 0; q < 200; ++q) {
    const pcl::PointXYZ p(u(rng), u(rng), u(rng) * 0.2f);
    std::vector<std::pair<float, int>> all;
    for (int i = 0; i < 5000; ++i)
      all.emplace_back(
          ((*cloud)[i].getVector3fMap() - p.getVector3fMap()).squaredNorm(), i);
    std::sort(all.begin(), all.end());
    ASSERT_EQ(tree.nearestKSearch(p, 7, idx, d2), 7);
    for (int j = 0; j < 7; ++j)
      EXPECT_FLOAT_EQ(d2[j], all[j].first);
    EXPECT_EQ(idx[0], all[0].second);
    const float r = 1.5f;
    std::size_t within = 0;
    while (within < all.size() && all[within].first <= r * r)
      ++within;
    ASSERT_EQ(tree.radiusSearch(p, r, idx, d2), static_cast<int>(within));
    EXPECT_TRUE(std::is_sorted(d2.begin(), d2.end()));
    const int capped = tree.radiusSearch(p, r, idx, d2, 20);
    ASSERT_EQ(capped, static_cast<int>(std::min<std::size_t>(20, within)));
    for (int j = 0; j < capped; ++j)
      EXPECT_FLOAT_EQ(d2[j], all[j].first);
    // The batch tree (what ICP and the Gaussians query) gives the same neighbours.
    std::size_t nn[7];
    float nd2[7];
    tree.batchTree()->knnSearch(p.data, 1, 7, nn, nd2);
    EXPECT_EQ(nn[0], static_cast<std::size_t>(all[0].second));
    for (int j = 0; j < 7; ++j)
      EXPECT_FLOAT_EQ(nd2[j], all[j].first);
  }
  // A non-finite query finds nothing.
  EXPECT_EQ(tree.nearestKSearch(pcl::PointXYZ(NAN, 0, 0), 3, idx, d2), 0);
  EXPECT_EQ(tree.radiusSearch(pcl::PointXYZ(0, NAN, 0), 1.0, idx, d2), 0);

  // On a subset (indices, one of them the NaN point): results are cloud indices of the
  // subset's finite points.
  auto subset = pcl::make_shared<pcl::Indices>();
  for (int i = 1; i < 5001; i += 2)
    subset->push_back(i);
  subset->push_back(5000);
  tree.setInputCloud(cloud, subset);
  EXPECT_EQ(tree.size(), 2500u);
  EXPECT_EQ(tree.batchTree()->getInputCloud(), cloud);
  for (int q = 0; q < 50; ++q) {
    const pcl::PointXYZ p(u(rng), u(rng), u(rng) * 0.2f);
    float best = std::numeric_limits<float>::infinity();
    int best_i = -1;
    for (int i = 1; i < 5000; i += 2) {
      const float d = ((*cloud)[i].getVector3fMap() - p.getVector3fMap()).squaredNorm();
      if (d < best) {
        best = d;
        best_i = i;
      }
    }
    ASSERT_EQ(tree.nearestKSearch(p, 1, idx, d2), 1);
    EXPECT_EQ(idx[0], best_i);
    EXPECT_FLOAT_EQ(d2[0], best);
  }
}

} // namespace
