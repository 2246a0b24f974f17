// Target Gaussians: normals on analytic surfaces, clamp, invalid neighbourhoods; the
// batch kd-tree against pcl::KdTreeFLANN.
#include "surfaces.h"

#include <pcl_penalty_icp/correspondence_estimation_omp.h>
#include <pcl_penalty_icp/target_gaussians.h>

#include <pcl/common/transforms.h>
#include <pcl/search/kdtree.h>

#include <gtest/gtest.h>

#include <random>

using namespace pcl_penalty_icp;

TEST(TargetGaussians, PlaneNormalAndClamp)
{
  auto plane = ppi_test::makePlane<pcl::PointXYZ>(5, 0.2);
  PointGaussians g;
  GaussianEstimationParams params;
  computePointGaussians<pcl::PointXYZ>(plane, params, g);
  ASSERT_EQ(g.size(), plane->size());
  for (const auto& gi : g) {
    ASSERT_TRUE(gi.valid);
    EXPECT_NEAR(std::abs(gi.eigenvectors.col(0).z()), 1.0, 1e-5);
    // A perfect plane has l1 = 0: clamped to the floor.
    EXPECT_NEAR(gi.eigenvalues(0),
                std::max(params.min_eigenvalue,
                         params.min_eigenvalue_ratio * gi.eigenvalues(2)),
                1e-7);
    EXPECT_LE(gi.eigenvalues(0), gi.eigenvalues(1));
    EXPECT_LE(gi.eigenvalues(1), gi.eigenvalues(2));
  }
  EXPECT_NEAR(medianSmallestEigenvalue(g), params.min_eigenvalue, 1e-6);
}

TEST(TargetGaussians, NoisyPlaneThicknessGivesScale)
{
  const double sigma = 0.03;
  auto scene = ppi_test::makeScene<pcl::PointXYZ>(sigma, 3, 0.2);
  PointGaussians g;
  GaussianEstimationParams params;
  params.k_neighbours = 30;
  computePointGaussians<pcl::PointXYZ>(scene, params, g);
  const double l1 = medianSmallestEigenvalue(g);
  // A k-neighbourhood's PCA underestimates the noise variance a little.
  EXPECT_GT(l1, 0.3 * sigma * sigma);
  EXPECT_LT(l1, 1.5 * sigma * sigma);
}

TEST(TargetGaussians, PlaneThicknessIgnoresClutter)
{
  // A noisy plane scene next to a larger "bush" of uniform clutter: the median l1 over
  // all Gaussians measures the bush, the planar median the plane's noise.
  const double sigma = 0.02;
  auto scene = ppi_test::makeScene<pcl::PointXYZ>(sigma, 3, 0.2);
  const std::size_t plane_points = scene->size();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.f, 4.f);
  for (std::size_t i = 0; i < 2 * plane_points; ++i)
    scene->push_back(pcl::PointXYZ(20.f + u(rng), u(rng), u(rng)));
  PointGaussians g;
  GaussianEstimationParams params;
  params.k_neighbours = 30;
  computePointGaussians<pcl::PointXYZ>(scene, params, g);
  const double all = medianSmallestEigenvalue(g);
  const double planar = medianPlaneVariance(g);
  EXPECT_GT(all, 10.0 * sigma * sigma);
  EXPECT_GT(planar, 0.3 * sigma * sigma);
  EXPECT_LT(planar, 1.5 * sigma * sigma);
  // Without enough planar Gaussians it falls back to the median over all.
  EXPECT_DOUBLE_EQ(medianPlaneVariance(g, 0.1, 0.9), all);
  EXPECT_EQ(medianPlaneVariance(PointGaussians()), 0.0);
}

TEST(TargetGaussians, InvalidForNaNAndSparse)
{
  auto cloud = ppi_test::makePlane<pcl::PointXYZ>(2, 0.5);
  pcl::PointXYZ nan;
  nan.x = nan.y = nan.z = std::numeric_limits<float>::quiet_NaN();
  cloud->push_back(nan);
  cloud->is_dense = false;
  PointGaussians g;
  GaussianEstimationParams params;
  params.radius = 0.6; // only the 4-connected neighbours are inside
  params.min_neighbours = 6;
  computePointGaussians<pcl::PointXYZ>(cloud, params, g);
  ASSERT_EQ(g.size(), cloud->size());
  EXPECT_FALSE(g.back().valid);
  std::size_t valid = 0;
  for (const auto& gi : g)
    valid += gi.valid;
  EXPECT_EQ(valid, 0u); // 5 neighbours at most within 0.6 m on a 0.5 m grid
}

TEST(TargetGaussians, FromCovarianceAndNormal)
{
  Eigen::Matrix3d C = Eigen::Vector3d(1e-6, 0.5, 2.0).asDiagonal();
  PointGaussian g = gaussianFromCovariance(C);
  ASSERT_TRUE(g.valid);
  EXPECT_NEAR(g.eigenvalues(0), 2e-3, 1e-9); // ratio clamp 1e-3 * l3
  EXPECT_NEAR(std::abs(g.eigenvectors.col(0).x()), 1.0, 1e-6);
  C(0, 0) = NAN;
  EXPECT_FALSE(gaussianFromCovariance(C).valid);
  PointGaussian gn = gaussianFromNormal({0, 2, 0}, 1e-4, 1.0);
  ASSERT_TRUE(gn.valid);
  EXPECT_NEAR(gn.eigenvectors.col(0).y(), 1.0, 1e-6);
  EXPECT_TRUE(gn.covariance().isApprox(
      Eigen::Vector3d(1, 1e-4, 1).asDiagonal().toDenseMatrix(), 1e-5));
  EXPECT_FALSE(gaussianFromNormal({0, 0, 0}, 1e-4, 1.0).valid);
}

// The batch kd-tree answers exactly what pcl::KdTreeFLANN answers, NaN points skipped.
TEST(TargetGaussians, BatchTreeMatchesKdTreeFlann)
{
  auto cloud = ppi_test::makeScene<pcl::PointXYZ>(0.03, 5, 0.3);
  pcl::PointXYZ nan;
  nan.x = nan.y = nan.z = std::numeric_limits<float>::quiet_NaN();
  cloud->insert(cloud->begin() + 7, nan);
  cloud->push_back(nan);
  cloud->is_dense = false;
  for (double radius : {0.0, 0.5}) {
    GaussianEstimationParams params;
    params.radius = radius;
    pcl::KdTreeFLANN<pcl::PointXYZ> flann;
    flann.setInputCloud(cloud);
    const BatchKdTree<pcl::PointXYZ> batch(cloud);
    EXPECT_EQ(batch.size(), cloud->size() - 2);
    PointGaussians a, b;
    computePointGaussians(*cloud, flann, params, a);
    computePointGaussians(*cloud, batch, params, b);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].valid, b[i].valid) << i;
      if (!a[i].valid)
        continue;
      EXPECT_TRUE(a[i].eigenvalues.isApprox(b[i].eigenvalues, 1e-6f)) << i;
      EXPECT_TRUE(a[i].covariance().isApprox(b[i].covariance(), 1e-6)) << i;
    }
  }
}

TEST(TargetGaussians, BatchCorrespondencesMatchPcl)
{
  auto tgt = ppi_test::makeScene<pcl::PointXYZ>(0.03, 6, 0.3);
  auto src = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::transformPointCloud(
      *ppi_test::makeScene<pcl::PointXYZ>(0.03, 7, 0.3),
      *src,
      ppi_test::makeTransform(0.01, -0.02, 0.05, Eigen::Vector3d(0.2, -0.1, 0.05)));
  // PCL's own estimator asserts on NaN: it sees the finite points, ours one more NaN.
  pcl::registration::CorrespondenceEstimation<pcl::PointXYZ, pcl::PointXYZ> ref;
  ref.setInputSource(pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>(*src));
  pcl::PointXYZ nan;
  nan.x = nan.y = nan.z = std::numeric_limits<float>::quiet_NaN();
  src->push_back(nan);
  src->is_dense = false;
  ref.setInputTarget(tgt);
  pcl::Correspondences expected;
  ref.determineCorrespondences(expected, 0.3);
  ASSERT_GT(expected.size(), src->size() / 2);

  // Own batch tree, a shared one, and a caller's search method (per-query path).
  for (int variant = 0; variant < 3; ++variant) {
    CorrespondenceEstimationOMP<pcl::PointXYZ, pcl::PointXYZ> ce;
    ce.setInputSource(src);
    ce.setInputTarget(tgt);
    if (variant == 1)
      ce.setBatchSearch(pcl::make_shared<const BatchKdTree<pcl::PointXYZ>>(tgt));
    if (variant == 2) {
      auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
      tree->setInputCloud(tgt);
      ce.setSearchMethodTarget(tree, true);
    }
    pcl::Correspondences got;
    ce.determineCorrespondences(got, 0.3);
    ASSERT_EQ(got.size(), expected.size()) << variant;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].index_query, expected[i].index_query) << variant;
      EXPECT_EQ(got[i].index_match, expected[i].index_match) << variant;
      EXPECT_FLOAT_EQ(got[i].distance, expected[i].distance) << variant;
    }
  }
}
