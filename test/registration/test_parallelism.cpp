// Parallelism: validation of the setting, bit-identical registrations for any thread
// count, and the stop rule of PenaltyIterativeClosestPoint on the real outdoor pair.
#include "real_pair_io.h"
#include "surfaces.h"

#include <pcl_penalty_icp/parallelism.h>
#include <pcl_penalty_icp/penalty_icp.h>

#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace pcl_penalty_icp;
using ppi_test::makeTransform;
using ppi_test::readMatrix;

namespace {
using P = pcl::PointXYZ;
constexpr double kDeg = M_PI / 180.0;
const std::string kData = PPI_SHARED_DATA_DIR "/registration/";

pcl::PointCloud<P>::Ptr
loadVoxel(const std::string& name, float leaf)
{
  auto in = pcl::make_shared<pcl::PointCloud<P>>();
  EXPECT_EQ(pcl::io::loadPCDFile(kData + name, *in), 0) << name;
  return ppi_test::voxel<P>(in, leaf);
}

// The bench's outdoor case: 0.25 m voxels, 2 deg / 0.37 m off the reference.
struct Outdoor
{
  pcl::PointCloud<P>::Ptr src, tgt;
  Eigen::Matrix4f T_ref, guess;
};

Outdoor
outdoor()
{
  Outdoor o;
  o.tgt = loadVoxel("outdoor_251370668.pcd", 0.25f);
  o.src = loadVoxel("outdoor_251371071.pcd", 0.25f);
  o.T_ref = readMatrix(kData + "outdoor_relative.txt");
  o.guess = makeTransform(0, 0, 2 * kDeg, {0.3, -0.2, 0.1}) * o.T_ref;
  return o;
}

bool
haveData()
{
  return std::filesystem::exists(kData + "outdoor_relative.txt");
}
} // namespace

TEST(Parallelism, ValidationRefusesAbsurdValues)
{
  EXPECT_NO_THROW(Parallelism{}.validate());
  Parallelism p;
  p.threads = -1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p.threads = Parallelism::kMaxThreads + 1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = Parallelism{};
  p.min_points_for_threads_search = static_cast<std::size_t>(-1); // a negative, cast
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = Parallelism{};
  p.min_pairs_for_threads_accumulation = Parallelism::kMaxMinimum + 1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  // The setters refuse them too and keep the previous setting.
  PenaltyIterativeClosestPoint<P, P> icp;
  Parallelism bad;
  bad.threads = -4;
  EXPECT_THROW(icp.setParallelism(bad), std::invalid_argument);
  EXPECT_EQ(icp.getParallelism().threads, 0);
  EXPECT_THROW(icp.getEstimator()->setParallelism(bad), std::invalid_argument);
  // The default keeps the mapper's historical threshold.
  EXPECT_EQ(Parallelism{}.min_points_for_threads_gaussians,
            static_cast<std::size_t>(detail::kParallelGaussians));
}

TEST(Parallelism, OneAndTwoThreadsGiveBitIdenticalTransforms)
{
  if (!haveData())
    GTEST_SKIP() << "../shared/data/registration not found";
  const Outdoor o = outdoor();
  for (CostMode mode : {CostMode::PointToPlane,
                        CostMode::PointToGaussian,
                        CostMode::GaussianToGaussian}) {
    std::vector<Eigen::Matrix4f> T;
    std::vector<std::size_t> iterations;
    for (int threads : {1, 2}) {
      Parallelism par;
      par.threads = threads;
      // Every stage parallel even for these small clouds.
      par.min_points_for_threads_gaussians = 1;
      par.min_points_for_threads_search = 1;
      par.min_pairs_for_threads_accumulation = 1;
      PenaltyIterativeClosestPoint<P, P> icp;
      icp.setParallelism(par);
      icp.setCostMode(mode);
      icp.setMaxCorrespondenceDistance(1.0);
      icp.setMaximumIterations(50);
      icp.setTransformationEpsilon(1e-8);
      icp.setInputSource(o.src);
      icp.setInputTarget(o.tgt);
      pcl::PointCloud<P> out;
      icp.align(out, o.guess);
      ASSERT_TRUE(icp.hasConverged());
      T.push_back(icp.getFinalTransformation());
      iterations.push_back(icp.getTrace().size());
    }
    EXPECT_EQ(iterations[0], iterations[1]) << "mode " << int(mode);
    for (int i = 0; i < 16; ++i)
      EXPECT_EQ(T[0](i), T[1](i)) << "mode " << int(mode) << " entry " << i;
  }
}

// Point-to-plane on the outdoor pair wanders by ~1 mm steps for 10 iterations once the
// matching flips between neighbouring target points (see PenaltyIterativeClosestPoint's
// convergence rule): the stop rule ends it at the first iteration that does not lower
// the objective, with the lowest-objective pose, at least as close to the reference.
TEST(StopRule, PointToPlaneOnTheOutdoorPairStopsWhenTheObjectiveRises)
{
  if (!haveData())
    GTEST_SKIP() << "../shared/data/registration not found";
  const Outdoor o = outdoor();
  std::vector<std::size_t> iterations;
  std::vector<double> err_r;
  for (bool rule : {false, true}) {
    PenaltyIterativeClosestPoint<P, P> icp;
    icp.setStopWhenObjectiveRises(rule);
    icp.setCostMode(CostMode::PointToPlane);
    icp.setMaxCorrespondenceDistance(1.0);
    icp.setMaximumIterations(50);
    icp.setTransformationEpsilon(1e-8);
    icp.setInputSource(o.src);
    icp.setInputTarget(o.tgt);
    pcl::PointCloud<P> out;
    icp.align(out, o.guess);
    ASSERT_TRUE(icp.hasConverged());
    const auto& trace = icp.getTrace();
    iterations.push_back(trace.size());
    const auto [et, er] = ppi_test::poseError(icp.getFinalTransformation(), o.T_ref);
    err_r.push_back(er);
    EXPECT_LT(et, 0.03);
    if (rule) {
      // The last record is the rejected one: its objective did not fall.
      ASSERT_GE(trace.size(), 2u);
      EXPECT_GE(trace.back().objective, trace[trace.size() - 2].objective);
      for (std::size_t i = 1; i + 1 < trace.size(); ++i)
        EXPECT_LT(trace[i].objective, trace[i - 1].objective) << i;
    }
  }
  EXPECT_LT(iterations[1], iterations[0]);
  EXPECT_LE(iterations[1], 10u);
  EXPECT_LE(err_r[1], err_r[0] + 1e-6);
}
