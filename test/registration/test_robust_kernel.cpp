// Robust kernels: w(r) = rho'(r) / r checked numerically, limits and parsing, and
// the kernels' effect on a registration that sees what its target does not.
#include "icp_test_util.h"
#include "surfaces.h"

#include <pcl_penalty_icp/penalty_icp.h>
#include <pcl_penalty_icp/robust_kernel.h>

#include <pcl/common/transforms.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace pcl_penalty_icp;

class KernelTest : public ::testing::TestWithParam<RobustKernelType>
{
};

TEST_P(KernelTest, WeightIsDerivativeOfRhoOverR)
{
  RobustKernel k{GetParam(), 1.5};
  for (double r : {0.1, 0.7, 1.4, 2.0, 4.0, 9.0}) {
    const double h = 1e-6;
    const double drho = (k.rho(r + h) - k.rho(r - h)) / (2 * h);
    EXPECT_NEAR(k.weight(r), drho / r, 1e-6) << toString(GetParam()) << " r=" << r;
    EXPECT_GE(k.weight(r), 0.0);
    EXPECT_LE(k.weight(r), 1.0 + 1e-12);
  }
  EXPECT_NEAR(k.weight(1e-9), 1.0, 1e-9); // quadratic near zero
  if (GetParam() != RobustKernelType::None) {
    EXPECT_LT(k.weight(20.0), 0.1); // outliers are down-weighted
  }
}

INSTANTIATE_TEST_SUITE_P(AllKernels,
                         KernelTest,
                         ::testing::Values(RobustKernelType::None,
                                           RobustKernelType::Huber,
                                           RobustKernelType::Cauchy,
                                           RobustKernelType::GemanMcClure,
                                           RobustKernelType::Welsch));

TEST(Kernel, Parse)
{
  EXPECT_EQ(parseRobustKernelType("Huber"), RobustKernelType::Huber);
  EXPECT_EQ(parseRobustKernelType("gm"), RobustKernelType::GemanMcClure);
  EXPECT_EQ(parseRobustKernelType(toString(RobustKernelType::Welsch)),
            RobustKernelType::Welsch);
  EXPECT_THROW(parseRobustKernelType("tukey2"), std::invalid_argument);
}

// Why the mapper registers with Cauchy (icp.robust_kernel): a lidar moving through a
// forest sees the far sides of the trunks it has passed, which the map (built from
// behind) does not hold. Those returns lie up to a trunk's diameter from the map's
// near sides, inside the correspondence distance, and pull the scan back toward where
// it came from. Huber's weight k / r leaves each of them a constant pull k, so the
// registration lags (a scale error that accumulates along the track); Cauchy's
// influence falls off as k^2 / r. Returns near a trunk's silhouette are close to the
// map under either kernel and hold both back alike, so the test asks only that Cauchy
// lags less. Target: a ground plane and the near halves of 0.15 m trunks; source: the
// same ground and the whole trunks, 0.3 m further along x.
class KernelEffect : public ::testing::TestWithParam<unsigned>
{
};

TEST_P(KernelEffect, UnseenFarSidesOfTrunksHoldHuberBackMoreThanCauchy)
{
  using P = pcl::PointXYZ;
  auto tgt = pcl::make_shared<pcl::PointCloud<P>>();
  auto scene = pcl::make_shared<pcl::PointCloud<P>>();
  std::mt19937 rng(GetParam());
  std::normal_distribution<float> noise(0.0f, 0.01f);
  for (float x = -10; x <= 10; x += 0.4f)
    for (float y = -10; y <= 10; y += 0.4f) {
      const P g(x + noise(rng), y + noise(rng), noise(rng));
      tgt->push_back(g);
      scene->push_back(P(x + noise(rng), y + noise(rng), noise(rng)));
    }
  const float r = 0.15f;
  std::uniform_real_distribution<float> jitter(-0.5f, 0.5f);
  for (float tx = -9; tx <= 9; tx += 3.0f)
    for (float ty = -9; ty <= 9; ty += 3.0f) {
      const float cx = tx + jitter(rng), cy = ty + jitter(rng);
      for (float z = 0.2f; z <= 3.0f; z += 0.2f)
        for (int a = 0; a < 16; ++a) {
          const float phi = a * static_cast<float>(2 * M_PI / 16);
          const P p(cx + r * std::cos(phi) + noise(rng),
                    cy + r * std::sin(phi) + noise(rng),
                    z + noise(rng));
          scene->push_back(p);
          if (std::cos(phi) < 0.0f) // the near side, facing -x
            tgt->push_back(p);
        }
    }
  const Eigen::Matrix4f T_true = ppi_test::makeTransform(0, 0, 0, {0.3, 0, 0});
  auto src = pcl::make_shared<pcl::PointCloud<P>>();
  pcl::transformPointCloud(*scene, *src, Eigen::Matrix4f(T_true.inverse()));
  auto along = [&](RobustKernelType type) {
    PenaltyIterativeClosestPoint<P, P> icp;
    icp.setMaxCorrespondenceDistance(1.0); // the mapper's
    icp.setMaximumIterations(50);
    icp.setWeighting(Weighting::Information);
    icp.setRobustKernel({type, 3.0});
    icp.setInputSource(src);
    icp.setInputTarget(tgt);
    pcl::PointCloud<P> out;
    icp.align(out);
    EXPECT_TRUE(icp.hasConverged()) << toString(type);
    return static_cast<double>(icp.getFinalTransformation()(0, 3));
  };
  const double huber = along(RobustKernelType::Huber);
  const double cauchy = along(RobustKernelType::Cauchy);
  std::printf("along-track estimate of a 0.3 m move: Huber %.4f m, Cauchy %.4f m\n",
              huber,
              cauchy);
  EXPECT_LT(huber, 0.3 - 0.01); // held back by the far sides
  EXPECT_LT(std::abs(0.3 - cauchy), 0.3 - huber);
}

INSTANTIATE_TEST_SUITE_P(Seeds, KernelEffect, ::testing::Values(1u, 2u, 3u));

TEST(RobustSpread, IsOneForTheModelsNoise)
{
  std::mt19937 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<double> plane, gaussian;
  for (int i = 0; i < 20000; ++i) {
    plane.push_back(std::abs(n01(rng)));
    const Eigen::Vector3d e(n01(rng), n01(rng), n01(rng));
    gaussian.push_back(e.norm());
  }
  EXPECT_NEAR(robustSpread(plane, 1), 1.0, 0.02);
  EXPECT_NEAR(robustSpread(gaussian, 3), 1.0, 0.02);
  for (double& r : plane)
    r *= 7.0; // a pose error seven times the noise
  EXPECT_NEAR(robustSpread(plane, 1), 7.0, 0.15);
  std::vector<double> none;
  EXPECT_EQ(robustSpread(none, 1), 0.0);
}

// RobustKernel::adaptive_scale: from a start farther off than a few sigmas of the
// residuals' noise, the kernel is widened by the residuals' spread (every residual then
// carries the pose error); at convergence it is the fixed kernel, with the fixed
// kernel's answer.
TEST(RobustKernelAdaptiveScale, WideWhileFarOffTheFixedKernelAtConvergence)
{
  using P = pcl::PointXYZ;
  const Eigen::Matrix4f T_true
      = ppi_test::makeTransform(0.0, 0.0, 0.08, {0.6, -0.4, 0.1});
  auto tgt = ppi_test::makeScene<P>(0.01, 1);
  const auto src = ppi_test::clutteredScene(T_true); // 20 % clutter
  std::vector<IterationRecord> trace;
  auto align = [&](bool adaptive, const Eigen::Matrix4f& guess) {
    PenaltyIterativeClosestPoint<P, P> icp;
    icp.setMaxCorrespondenceDistance(1.5);
    icp.setMaximumIterations(60);
    icp.setWeighting(Weighting::Information);
    RobustKernel k{RobustKernelType::Cauchy, 3.0};
    k.adaptive_scale = adaptive;
    icp.setRobustKernel(k);
    icp.setInputSource(src);
    icp.setInputTarget(tgt);
    pcl::PointCloud<P> out;
    icp.align(out, guess);
    trace = icp.getTrace();
    return Eigen::Matrix4f(icp.getFinalTransformation());
  };
  const Eigen::Matrix4f fixed = align(false, Eigen::Matrix4f::Identity());
  for (const IterationRecord& r : trace)
    EXPECT_DOUBLE_EQ(r.kernel_scale, 3.0);
  const Eigen::Matrix4f adaptive = align(true, Eigen::Matrix4f::Identity());
  ASSERT_GE(trace.size(), 2u);
  EXPECT_GT(trace.front().kernel_scale, 10.0); // 0.73 m off: tens of sigmas
  EXPECT_NEAR(trace.back().kernel_scale, 3.0, 0.3);
  EXPECT_LT(ppi_test::poseError(adaptive, T_true).first, 0.01);
  EXPECT_LT(ppi_test::poseError(adaptive, fixed).first, 1e-3);
}
