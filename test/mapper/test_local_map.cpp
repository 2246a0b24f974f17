// LocalMap: epsilon insertion, the cut-map gathering and the compact Gaussians.
#include <pcl_penalty_icp/mapper/local_map.h>
#include <pcl_penalty_icp/mapper/target_point.h>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/octree/octree_search.h>

#include <gtest/gtest.h>

#include <algorithm>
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

// The epsilon insertion against the greedy rule it implements, on dense rings whose
// consecutive points are 1-3 cm apart (as a sweep's: the covering point of the
// previous query is tried first): a point is inserted exactly when no map point,
// older or inserted before it by the same call, lies within epsilon. The reference
// is that rule, point by point, on PCL's octree (points added as they are accepted).
TEST(LocalMap, EpsilonInsertionIsTheGreedyRule)
{
  mp::MapperConfig config;
  mp::LocalMap map(config.map, config.parallelism);
  const float eps = static_cast<float>(config.map.epsilon);
  auto ref = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::octree::OctreePointCloudSearch<pcl::PointXYZ> octree(eps);
  octree.setInputCloud(ref);
  const auto covered = [&](const pcl::PointXYZ& q) {
    pcl::Indices idx;
    std::vector<float> d2;
    octree.radiusSearch(q, eps, idx, d2);
    return std::any_of(d2.begin(), d2.end(), [&](float d) { return d < eps * eps; });
  };
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> step(0.01f, 0.03f), jitter(-0.01f, 0.01f);
  for (int sweep = 0; sweep < 3; ++sweep) {
    pcl::PointCloud<pcl::PointXYZ> pts;
    for (int ring = 0; ring < 8; ++ring) {
      const float r = 3.f + 1.5f * ring + 0.4f * sweep;
      for (float a = 0.f; a < 2.f * static_cast<float>(M_PI); a += step(rng) / r)
        pts.push_back(pcl::PointXYZ(r * std::cos(a) + 0.3f * sweep + jitter(rng),
                                    r * std::sin(a) + jitter(rng),
                                    -1.7f + 0.01f * ring + jitter(rng)));
    }
    std::size_t want = 0;
    for (const auto& q : pts) {
      if (covered(q))
        continue;
      octree.addPointToCloud(q, ref);
      ++want;
    }
    ASSERT_EQ(map.insert(pts), want) << "sweep " << sweep;
  }
  const auto all = map.points();
  ASSERT_EQ(all->size(), ref->size());
  for (std::size_t i = 0; i < ref->size(); ++i)
    ASSERT_TRUE((*all)[i].getVector3fMap() == (*ref)[i].getVector3fMap())
        << "map point " << i;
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
