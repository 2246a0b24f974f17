// Target Gaussians: normals on analytic surfaces, clamp, invalid neighbourhoods.
#include "surfaces.h"

#include <pcl_penalty_icp/target_gaussians.h>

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
