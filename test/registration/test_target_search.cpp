// The target search behind PenaltyIterativeClosestPoint's Gaussians and
// correspondences: its own BatchKdTree, a caller's PCL search method handed over with
// force_no_recompute, and a caller's BatchSearch (setTargetSearch) give one result.
#include "icp_test_util.h"
#include "surfaces.h"

#include <pcl_penalty_icp/penalty_icp.h>

#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <limits>

using namespace pcl_penalty_icp;
using ppi_test::configure;
using ppi_test::offsetScene;

namespace {
using P = pcl::PointXYZ;

// Aligns src to tgt in both cost modes, once with the ICP's own trees and once with a
// caller search method of type Tree (force_no_recompute), after `extra` has set up the
// second ICP further, and expects the same result.
template <typename Tree>
void
expectCallerTreeGivesOwnResult(
    const pcl::PointCloud<P>::Ptr& src,
    const pcl::PointCloud<P>::Ptr& tgt,
    const std::function<void(const Tree&)>& check = [](const Tree&) {},
    const std::function<void(PenaltyIterativeClosestPoint<P, P>&)>& extra
    = [](PenaltyIterativeClosestPoint<P, P>&) {})
{
  for (auto mode : {CostMode::PointToPlane, CostMode::PointToGaussian}) {
    PenaltyIterativeClosestPoint<P, P> own, shared;
    for (auto* icp : {&own, &shared}) {
      configure<P>(*icp);
      icp->setCostMode(mode);
      icp->setInputSource(src);
      icp->setInputTarget(tgt);
    }
    auto tree = pcl::make_shared<Tree>();
    tree->setInputCloud(tgt);
    shared.setSearchMethodTarget(tree, true);
    extra(shared);
    pcl::PointCloud<P> out;
    own.align(out);
    shared.align(out);
    ASSERT_TRUE(own.hasConverged());
    ASSERT_TRUE(shared.hasConverged());
    EXPECT_EQ(shared.getSearchMethodTarget(), tree);
    check(*tree);
    EXPECT_EQ(own.getTrace().size(), shared.getTrace().size());
    EXPECT_TRUE(
        own.getFinalTransformation().isApprox(shared.getFinalTransformation(), 1e-5f));
  }
}

/// A PCL search method that counts its single-point queries.
class CountingTree : public pcl::search::KdTree<P>
{
public:
  int
  nearestKSearch(const P& point,
                 int k,
                 pcl::Indices& k_indices,
                 std::vector<float>& k_sqr_distances) const override
  {
    ++queries;
    return pcl::search::KdTree<P>::nearestKSearch(point, k, k_indices, k_sqr_distances);
  }
  mutable std::atomic<std::size_t> queries{0};
};
} // namespace

// A search method handed over with force_no_recompute (the PCL way of sharing a tree)
// is used for the Gaussians and the correspondences, and gives the batch tree's result.
TEST(PenaltyIcp, CallerSearchMethodGivesTheSameResult)
{
  auto tgt = ppi_test::makeScene<P>(0.01, 1);
  auto src = offsetScene();
  expectCallerTreeGivesOwnResult<CountingTree>(
      src, tgt, [](const CountingTree& tree) { EXPECT_GT(tree.queries.load(), 0u); });
}

// A caller's batch search of the target (setTargetSearch, as the mapper's cut map
// gives) is queried for the Gaussians and the correspondences instead of the search
// method, and gives the default result.
TEST(PenaltyIcp, CallerBatchTreeGivesTheSameResult)
{
  auto tgt = ppi_test::makeScene<P>(0.01, 1);
  auto src = offsetScene();
  src->push_back(P(NAN, 0, 0));
  expectCallerTreeGivesOwnResult<CountingTree>(
      src,
      tgt,
      [](const CountingTree& tree) { EXPECT_EQ(tree.queries.load(), 0u); },
      [&tgt](PenaltyIterativeClosestPoint<P, P>& icp) {
        icp.setTargetSearch(pcl::make_shared<const BatchKdTree<P>>(tgt));
      });
}

// With a caller's batch search Registration builds no kd-tree of its own, and the
// fitness score (pcl::Registration's definition) comes from the same search, NaN
// points skipped.
TEST(PenaltyIcp, FitnessScoreThroughTheTargetSearch)
{
  auto tgt = ppi_test::makeScene<P>(0.01, 1);
  auto src = offsetScene();
  PenaltyIterativeClosestPoint<P, P> icp;
  configure<P>(icp);
  icp.setInputSource(src);
  icp.setInputTarget(tgt);
  icp.setTargetSearch(pcl::make_shared<const BatchKdTree<P>>(tgt));
  pcl::PointCloud<P> out;
  icp.align(out);
  ASSERT_TRUE(icp.hasConverged());
  // The reference: brute-force nearest neighbours at the final transform.
  pcl::PointCloud<P> aligned;
  pcl::transformPointCloud(*src, aligned, icp.getFinalTransformation());
  for (const double max_range : {std::numeric_limits<double>::max(), 1e-4}) {
    double sum = 0.0;
    int used = 0;
    for (const auto& p : aligned) {
      float best = std::numeric_limits<float>::infinity();
      for (const auto& q : *tgt)
        best = std::min(best, (p.getVector3fMap() - q.getVector3fMap()).squaredNorm());
      if (best <= max_range) {
        sum += best;
        ++used;
      }
    }
    ASSERT_GT(used, 0);
    EXPECT_NEAR(icp.getFitnessScore(max_range), sum / used, 1e-6 * sum / used);
  }

  auto nan_src = pcl::make_shared<pcl::PointCloud<P>>(*src);
  for (auto& p : *nan_src)
    p.x = std::numeric_limits<float>::quiet_NaN();
  icp.setInputSource(nan_src);
  icp.align(out);
  EXPECT_FALSE(icp.hasConverged());
  EXPECT_EQ(icp.getFitnessScore(), std::numeric_limits<double>::max());
}
