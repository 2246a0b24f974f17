// LocalMap: epsilon insertion, the cut-map gathering and the compact Gaussians.
#include <pcl_penalty_icp/mapper/local_map.h>
#include <pcl_penalty_icp/mapper/target_point.h>

#include <pcl/kdtree/kdtree_flann.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace mp = pcl_penalty_icp::mapper;

namespace {

TEST(LocalMap, EpsilonInsertionAndCut)
{
  mp::MapperConfig config;
  mp::LocalMap map(config.map, config.parallelism);
  pcl::PointCloud<pcl::PointXYZ> pts;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-60.f, 60.f);
  for (int i = 0; i < 200000; ++i)
    pts.push_back(pcl::PointXYZ(u(rng), u(rng), 0.05f * u(rng)));
  pts.push_back(pcl::PointXYZ(NAN, 0, 0));
  const std::size_t added = map.insert(pts);
  EXPECT_EQ(added, map.size());
  EXPECT_LT(map.size(), pts.size());
  EXPECT_EQ(map.insert(pts), 0u); // everything already within epsilon
  const auto all = map.points();
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(all);
  pcl::Indices idx;
  std::vector<float> d2;
  for (std::size_t i = 0; i < all->size(); i += 3) {
    tree.nearestKSearch((*all)[i], 2, idx, d2);
    ASSERT_GE(std::sqrt(d2[1]), config.map.epsilon * (1 - 1e-4));
  }
  pcl::PointCloud<pcl::PointXYZ> cut;
  std::vector<mp::TargetRef> refs;
  map.gatherTarget(Eigen::Vector3d(10, 0, 0), 20.0, cut, refs);
  ASSERT_FALSE(cut.empty());
  std::size_t expected = 0;
  map.gatherTarget(Eigen::Vector3d::Zero(), 0.0, pts, refs);
  for (const auto& p : pts)
    expected += (p.getVector3fMap().cast<double>() - Eigen::Vector3d(10, 0, 0)).norm()
                <= 20.0;
  EXPECT_EQ(cut.size(), expected);
  EXPECT_GT(map.memoryBytes(), map.size() * 16); // at least xyz + chain per point
}

TEST(LocalMap, CompactGaussianRoundTrip)
{
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Matrix3d A;
    for (int i = 0; i < 9; ++i)
      A(i / 3, i % 3) = n(rng);
    const pcl_penalty_icp::PointGaussian g
        = pcl_penalty_icp::gaussianFromCovariance(A * A.transpose() * 0.01);
    ASSERT_TRUE(g.valid);
    mp::TargetPoint tp;
    tp.setGaussian(g, true);
    EXPECT_TRUE(tp.final());
    EXPECT_TRUE(tp.valid());
    const pcl_penalty_icp::PointGaussian h = tp.gaussian();
    ASSERT_TRUE(h.valid);
    EXPECT_LT((h.covariance() - g.covariance()).norm(), 1e-4 * g.covariance().norm());
    EXPECT_NEAR(std::abs(tp.normal().dot(g.eigenvectors.col(0))), 1.0, 1e-6);
  }
  mp::TargetPoint none;
  none.setGaussian(pcl_penalty_icp::PointGaussian(), false);
  EXPECT_FALSE(none.valid());
  EXPECT_FALSE(none.gaussian().valid);
}

TEST(LocalMap, PointsWithNormalsLeavesTheMapUnchanged)
{
  // A plane no cut map has seen yet: its Gaussians are computed for the output only.
  mp::MapperConfig config;
  mp::LocalMap map(config.map, config.parallelism);
  pcl::PointCloud<pcl::PointXYZ> pts;
  for (float x = 0.f; x < 10.f; x += 0.1f)
    for (float y = 0.f; y < 10.f; y += 0.1f)
      pts.push_back(pcl::PointXYZ(x, y, 0.f));
  map.insert(pts);
  ASSERT_GT(map.targetSize(), 100u);
  const auto first = map.pointsWithNormals();
  std::size_t with_normal = 0;
  for (const auto& p : *first)
    with_normal += std::isfinite(p.normal_z) ? 1 : 0;
  EXPECT_GT(with_normal, first->size() / 2);
  for (mp::TargetRef t = 0; t < map.targetSize(); ++t) {
    ASSERT_FALSE(map.target(t).valid()) << t;
    ASSERT_EQ(map.target(t).computed_count_, mp::TargetPoint::kNever) << t;
  }
  const auto second = map.pointsWithNormals();
  ASSERT_EQ(second->size(), first->size());
  const auto same = [](float a, float b) { return a == b || (a != a && b != b); };
  for (std::size_t i = 0; i < first->size(); ++i) {
    const auto &a = (*first)[i], &b = (*second)[i];
    ASSERT_TRUE(same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z)
                && same(a.normal_x, b.normal_x) && same(a.normal_y, b.normal_y)
                && same(a.normal_z, b.normal_z) && same(a.curvature, b.curvature))
        << i;
  }
}

} // namespace
