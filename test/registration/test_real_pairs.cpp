// Real scans from ../shared/data: the Stanford bunny pair (bun0/bun4) and the outdoor
// lidar pair with its reference transform (outdoor_relative.txt).
#include "real_pair_io.h"
#include "surfaces.h"

#include <pcl_penalty_icp/penalty_icp.h>

#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/registration/icp.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace pcl_penalty_icp;
using ppi_test::makeTransform;
using ppi_test::poseError;
using ppi_test::readMatrix;
using ppi_test::voxel;

namespace {
constexpr double kDeg = M_PI / 180.0;
const std::string kData = PPI_SHARED_DATA_DIR "/registration/";

bool
haveData()
{
  return std::filesystem::exists(kData + "outdoor_relative.txt");
}

template <typename P>
typename pcl::PointCloud<P>::Ptr
load(const std::string& name)
{
  auto cloud = pcl::make_shared<pcl::PointCloud<P>>();
  EXPECT_EQ(pcl::io::loadPCDFile(kData + name, *cloud), 0) << name;
  return cloud;
}

} // namespace

TEST(RealPairs, OutdoorPairWithinReferenceFromPerturbedGuesses)
{
  if (!haveData())
    GTEST_SKIP() << "../shared/data/registration not found";
  using P = pcl::PointXYZ;
  const auto tgt = voxel<P>(load<P>("outdoor_251370668.pcd"), 0.1f);
  const auto src = voxel<P>(load<P>("outdoor_251371071.pcd"), 0.25f);
  const Eigen::Matrix4f T_ref = readMatrix(kData + "outdoor_relative.txt");
  const std::vector<Eigen::Matrix4f> perturb{
      makeTransform(0, 0, 5 * kDeg, {0.5, 0, 0}),
      makeTransform(0, 0, -5 * kDeg, {0, 0.5, 0}),
      makeTransform(5 * kDeg, 0, 0, {0, 0, 0.5}),
      makeTransform(0, 5 * kDeg, 0, {-0.35, -0.35, 0})};
  // The reference is a GICP solution. The Gaussian modes agree with it within the
  // reference's own accuracy, 2 cm / 0.25 deg (Gaussian-to-Gaussian: 2.03 cm measured,
  // so 2.5 cm); point-to-plane converges, from every guess, to an optimum 2.2-2.3 cm /
  // 0.28 deg away from it (measured), so it gets 3 cm / 0.35 deg.
  struct Case
  {
    CostMode mode;
    double max_t, max_r_deg;
  };
  for (const Case c : {Case{CostMode::PointToGaussian, 0.02, 0.25},
                       Case{CostMode::GaussianToGaussian, 0.025, 0.25},
                       Case{CostMode::PointToPlane, 0.03, 0.35}}) {
    const CostMode mode = c.mode;
    PenaltyIterativeClosestPoint<P, P> icp;
    icp.setCostMode(mode);
    icp.setInputSource(src);
    icp.setInputTarget(tgt);
    GaussianEstimationParams gp;
    gp.k_neighbours = 20;
    icp.setGaussianEstimationParams(gp);
    icp.setTransformationEpsilon(1e-8);
    for (const auto& d : perturb) {
      // Coarse to fine, as one would with any ICP from a 5 deg guess.
      Eigen::Matrix4f T = d * T_ref;
      pcl::PointCloud<P> out;
      for (double dist : {3.0, 1.0, 0.5}) {
        icp.setMaxCorrespondenceDistance(dist);
        icp.setMaximumIterations(dist > 1.0 ? 20 : 40);
        icp.align(out, T);
        T = icp.getFinalTransformation();
      }
      EXPECT_TRUE(icp.hasConverged());
      const auto [et, er] = poseError(T, T_ref);
      EXPECT_LT(et, c.max_t) << "mode " << int(mode);
      EXPECT_LT(er, c.max_r_deg * kDeg) << "mode " << int(mode);
    }
  }
}

TEST(RealPairs, BunnyKnownTransformAndBun0ToBun4)
{
  if (!haveData())
    GTEST_SKIP() << "../shared/data/registration not found";
  using P = pcl::PointNormal;
  const auto bun0 = load<P>("bun0.pcd");
  const auto bun4 = load<P>("bun4.pcd");
  ASSERT_EQ(bun0->size(), 397u);
  ASSERT_EQ(bun4->size(), 361u);
  // 1. A known transform of the real scan is recovered.
  const Eigen::Matrix4f T_true
      = makeTransform(3 * kDeg, -2 * kDeg, 5 * kDeg, {0.01, -0.005, 0.008});
  auto moved = pcl::make_shared<pcl::PointCloud<P>>();
  pcl::transformPointCloudWithNormals(*bun0, *moved, Eigen::Matrix4f(T_true.inverse()));
  for (CostMode mode : {CostMode::PointToPlane,
                        CostMode::PointToGaussian,
                        CostMode::GaussianToGaussian}) {
    PenaltyIterativeClosestPoint<P, P> icp;
    icp.setCostMode(mode);
    icp.setGaussianEstimationParams({10, 0.0, 5, 1e-7, 1e-3});
    icp.setMaxCorrespondenceDistance(0.02);
    icp.setMaximumIterations(50);
    icp.setTransformationEpsilon(1e-10);
    icp.setInputSource(moved);
    icp.setInputTarget(bun0);
    pcl::PointCloud<P> out;
    icp.align(out);
    const auto [et, er] = poseError(icp.getFinalTransformation(), T_true);
    EXPECT_LT(et, 1e-3) << "mode " << int(mode);
    EXPECT_LT(er, 0.1 * kDeg) << "mode " << int(mode);
  }
  // 2. bun0 -> bun4 (about 28 deg apart, no ground truth): agrees with
  // pcl::IterativeClosestPoint run with the settings of PCL's own registration test.
  // Point-to-plane on this 400-point scan has its own optimum (30.8 deg measured with
  // k = 10 vs PCL's point-to-point 28.3 deg), so: within 4 deg and 1.3x its fitness.
  pcl::IterativeClosestPoint<P, P> ref;
  ref.setMaximumIterations(50);
  ref.setTransformationEpsilon(1e-8);
  ref.setMaxCorrespondenceDistance(0.05);
  ref.setInputSource(bun0);
  ref.setInputTarget(bun4);
  pcl::PointCloud<P> out;
  ref.align(out);
  PenaltyIterativeClosestPoint<P, P> icp;
  icp.setGaussianEstimationParams({10, 0.0, 5, 1e-7, 1e-3});
  icp.setMaximumIterations(50);
  icp.setTransformationEpsilon(1e-8);
  icp.setMaxCorrespondenceDistance(0.05);
  icp.setInputSource(bun0);
  icp.setInputTarget(bun4);
  icp.align(out);
  EXPECT_TRUE(icp.hasConverged());
  const auto [et, er]
      = poseError(icp.getFinalTransformation(), ref.getFinalTransformation());
  const double angle
      = Eigen::AngleAxisf(
            Eigen::Matrix3f(icp.getFinalTransformation().topLeftCorner<3, 3>()))
            .angle();
  const double ref_angle
      = Eigen::AngleAxisf(
            Eigen::Matrix3f(ref.getFinalTransformation().topLeftCorner<3, 3>()))
            .angle();
  EXPECT_LT(et, 0.01) << icp.getFinalTransformation() << "\n\n"
                      << ref.getFinalTransformation();
  EXPECT_LT(er, 4 * kDeg) << angle / kDeg << " vs " << ref_angle / kDeg;
  EXPECT_NEAR(ref_angle, 28.3 * kDeg, 0.5 * kDeg); // PCL's own reference value
  EXPECT_LT(icp.getFitnessScore(), 1.3 * ref.getFitnessScore());
}
