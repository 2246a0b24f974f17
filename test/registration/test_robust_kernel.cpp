// Robust kernels: w(r) = rho'(r) / r checked numerically, limits and parsing.
#include <pcl_penalty_icp/robust_kernel.h>

#include <gtest/gtest.h>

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
