// PenaltyIterativeClosestPoint: known transforms on analytic surfaces (over point
// types, noise and cost modes), drop-in use through pcl::Registration, degenerate
// geometry with and without GNSS, bad input, diagnostics.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
// GCC 12 flags Eigen's temporaries inside
// pcl::registration::TransformationEstimationSVD (the drop-in checks run PCL's own
// estimator) as used after free: a false positive of its -Wuse-after-free in code
// inlined from PCL's and Eigen's headers.
#pragma GCC diagnostic ignored "-Wuse-after-free"
#endif
#include "icp_test_util.h"
#include "surfaces.h"

#include <pcl_penalty_icp/penalty_icp.h>

#include <pcl/common/centroid.h>
#include <pcl/registration/correspondence_rejection_one_to_one.h>
#include <pcl/registration/icp.h>

#include <gtest/gtest.h>

using namespace pcl_penalty_icp;
using ppi_test::configure;
using ppi_test::makeTransform;
using ppi_test::offsetScene;
using ppi_test::poseError;

namespace {
constexpr double kDeg = M_PI / 180.0;

// Written against the PCL base class only: the drop-in contract.
template <typename PointT>
Eigen::Matrix4f
alignThroughBase(pcl::Registration<PointT, PointT>& reg,
                 const typename pcl::PointCloud<PointT>::Ptr& src,
                 const typename pcl::PointCloud<PointT>::Ptr& tgt,
                 const Eigen::Matrix4f& guess,
                 bool* converged = nullptr)
{
  reg.setInputSource(src);
  reg.setInputTarget(tgt);
  pcl::PointCloud<PointT> out;
  reg.align(out, guess);
  EXPECT_EQ(out.size(), src->size());
  if (converged)
    *converged = reg.hasConverged();
  return reg.getFinalTransformation();
}

// Guesses up to 0.5 m and 5 deg away from the truth.
std::vector<Eigen::Matrix4f>
perturbations()
{
  return {makeTransform(5 * kDeg, 0, 0, {0.5, 0, 0}),
          makeTransform(0, -5 * kDeg, 0, {0, -0.5, 0}),
          makeTransform(0, 0, 5 * kDeg, {0, 0, 0.5}),
          makeTransform(2.9 * kDeg, 2.9 * kDeg, -2.9 * kDeg, {-0.29, 0.29, -0.29})};
}
} // namespace

template <typename PointT> class KnownTransform : public ::testing::Test
{
};
using PointTypes = ::testing::Types<pcl::PointXYZ, pcl::PointXYZI, pcl::PointNormal>;
TYPED_TEST_SUITE(KnownTransform, PointTypes);

TYPED_TEST(KnownTransform, RecoveredFromPerturbedGuesses)
{
  using PointT = TypeParam;
  const Eigen::Matrix4f T_true = makeTransform(0.05, -0.04, 0.6, {2.0, -1.0, 0.3});
  for (double sigma : {0.0, 0.01}) {
    auto tgt = ppi_test::makeScene<PointT>(sigma, 11);
    auto scene2 = ppi_test::makeScene<PointT>(sigma, 12);
    auto src = pcl::make_shared<pcl::PointCloud<PointT>>();
    pcl::transformPointCloud(*scene2, *src, Eigen::Matrix4f(T_true.inverse()));
    for (CostMode mode : {CostMode::PointToPlane,
                          CostMode::PointToGaussian,
                          CostMode::GaussianToGaussian}) {
      PenaltyIterativeClosestPoint<PointT, PointT> icp;
      configure<PointT>(icp);
      icp.setCostMode(mode);
      for (const auto& d : perturbations()) {
        bool ok = false;
        const Eigen::Matrix4f T
            = alignThroughBase<PointT>(icp, src, tgt, d * T_true, &ok);
        const auto [et, er] = poseError(T, T_true);
        EXPECT_TRUE(ok);
        EXPECT_LT(et, 0.02) << "sigma " << sigma << " mode " << int(mode);
        EXPECT_LT(er, 0.25 * kDeg) << "sigma " << sigma << " mode " << int(mode);
      }
    }
  }
}

TEST(PenaltyIcp, DropInForPclIcpWithRejectorsAndCriteria)
{
  using P = pcl::PointXYZ;
  // Small enough for point-to-point pcl::IterativeClosestPoint from identity.
  const Eigen::Matrix4f T_true = makeTransform(0.01, 0.01, -0.08, {0.2, 0.15, -0.05});
  auto tgt = ppi_test::makeScene<P>(0.005, 1);
  auto src = pcl::make_shared<pcl::PointCloud<P>>();
  pcl::transformPointCloud(
      *ppi_test::makeScene<P>(0.005, 2), *src, Eigen::Matrix4f(T_true.inverse()));

  pcl::IterativeClosestPoint<P, P> pcl_icp;
  PenaltyIterativeClosestPoint<P, P> ours;
  std::vector<pcl::Registration<P, P>*> regs{&pcl_icp, &ours};
  std::vector<double> errors;
  for (auto* reg : regs) {
    configure<P>(*reg);
    reg->addCorrespondenceRejector(
        pcl::make_shared<pcl::registration::CorrespondenceRejectorOneToOne>());
    bool ok = false;
    const Eigen::Matrix4f T
        = alignThroughBase<P>(*reg, src, tgt, Eigen::Matrix4f::Identity(), &ok);
    errors.push_back(poseError(T, T_true).first);
    EXPECT_TRUE(std::isfinite(reg->getFitnessScore())) << reg->getClassName();
  }
  // Point-to-point PCL ICP slides slowly on terrain; ours must do at least as well and
  // reach the truth.
  EXPECT_LE(errors[1], errors[0] + 1e-3);
  EXPECT_LT(errors[1], 0.02);
  EXPECT_TRUE(ours.hasConverged());
  EXPECT_LT(ours.getFitnessScore(), 1e-3);
  EXPECT_EQ(ours.getClassName(), "PenaltyIterativeClosestPoint");
  // The convergence criteria are PCL's own and report why the loop stopped.
  ours.setMaximumIterations(2);
  ours.setTransformationEpsilon(0);
  ours.setEuclideanFitnessEpsilon(-1);
  pcl::PointCloud<P> out;
  ours.align(out, makeTransform(0, 0, 0, {0.3, 0, 0}));
  EXPECT_EQ(ours.getConvergeCriteria()->getConvergenceState(),
            pcl::registration::DefaultConvergenceCriteria<
                float>::CONVERGENCE_CRITERIA_ITERATIONS);
  EXPECT_EQ(ours.getTrace().size(), 2u);
}

// The step-motion rule measures what a step does to the points, so one alignment
// converges after the same iterations wherever the frame's origin is; PCL's criterion
// on the increment's translation (about the origin) iterates longer far from it.
TEST(PenaltyIcp, StepMotionRuleDoesNotDependOnTheFrameOrigin)
{
  using P = pcl::PointXYZ;
  const Eigen::Matrix4f far = makeTransform(0, 0, 0, {400.0, -300.0, 20.0});
  const auto moved = [](const pcl::PointCloud<P>::Ptr& c, const Eigen::Matrix4f& T) {
    auto out = pcl::make_shared<pcl::PointCloud<P>>();
    pcl::transformPointCloud(*c, *out, T);
    return out;
  };
  const auto tgt = ppi_test::makeScene<P>(0.01, 1);
  const auto src = offsetScene();
  struct Run
  {
    std::size_t iterations;
    double error;
    bool converged;
    double last_motion;
  };
  const auto run = [&](const Eigen::Matrix4f& origin, bool motion_rule) {
    PenaltyIterativeClosestPoint<P, P> icp;
    configure<P>(icp);
    icp.setEuclideanFitnessEpsilon(-1);
    icp.setTransformationRotationEpsilon(std::cos(1e-3));
    if (motion_rule) {
      icp.setStepMotionEpsilon(1e-4);
      icp.setTransformationEpsilon(0.0);
    } else {
      icp.setTransformationEpsilon(1e-8); // 0.1 mm of translation about the origin
    }
    icp.setInputSource(moved(src, origin));
    icp.setInputTarget(moved(tgt, origin));
    pcl::PointCloud<P> out;
    icp.align(out);
    // The alignment in the near frame: origin^-1 T origin.
    const Eigen::Matrix4f T = origin.inverse() * icp.getFinalTransformation() * origin;
    const Eigen::Matrix4f T_true = makeTransform(0, 0, 0.05, {0.2, 0.1, 0}).inverse();
    return Run{icp.getTrace().size(),
               poseError(T, T_true).first,
               icp.hasConverged(),
               icp.getTrace().back().step_motion};
  };
  const Run near_motion = run(Eigen::Matrix4f::Identity(), true);
  const Run far_motion = run(far, true);
  ASSERT_TRUE(near_motion.converged);
  ASSERT_TRUE(far_motion.converged);
  EXPECT_LE(near_motion.last_motion, 1e-4);
  EXPECT_LE(far_motion.last_motion, 1e-4);
  EXPECT_NEAR(static_cast<double>(far_motion.iterations),
              static_cast<double>(near_motion.iterations),
              1.0);
  EXPECT_LT(near_motion.error, 0.02);
  EXPECT_LT(far_motion.error, 0.02);
  const Run near_pcl = run(Eigen::Matrix4f::Identity(), false);
  const Run far_pcl = run(far, false);
  EXPECT_GT(far_pcl.iterations, near_pcl.iterations);
  std::printf("iterations near/far: motion rule %zu/%zu, PCL's %zu/%zu\n",
              near_motion.iterations,
              far_motion.iterations,
              near_pcl.iterations,
              far_pcl.iterations);
}

TEST(PenaltyIcp, TraceHessianAndGaussiansOncePerTarget)
{
  using P = pcl::PointXYZ;
  auto tgt = ppi_test::makeScene<pcl::PointXYZ>(0.01, 1);
  auto src = offsetScene();
  PenaltyIterativeClosestPoint<P, P> icp;
  configure<P>(icp);
  icp.setInputSource(src);
  icp.setInputTarget(tgt);
  pcl::PointCloud<P> out;
  icp.align(out);
  ASSERT_TRUE(icp.hasConverged());
  const auto g1 = icp.getTargetGaussians();
  ASSERT_TRUE(g1);
  EXPECT_EQ(g1->size(), tgt->size());
  icp.align(out, makeTransform(0, 0, 0.01, {0.1, 0, 0}));
  EXPECT_EQ(icp.getTargetGaussians(), g1); // not recomputed per align
  icp.setInputTarget(tgt);
  icp.align(out);
  EXPECT_NE(icp.getTargetGaussians(), g1); // recomputed per setInputTarget

  const auto& trace = icp.getTrace();
  ASSERT_GE(trace.size(), 2u);
  EXPECT_LT(trace.back().cost, trace.front().cost);
  EXPECT_LT(trace.back().step_translation, trace.front().step_translation);
  const Matrix6d H = icp.getFinalHessian();
  EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-9 * H.cwiseAbs().maxCoeff());
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(H);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  EXPECT_NEAR(icp.getScale(), 1.0 / medianPlaneVariance(*g1), 1e-6 * icp.getScale());
}

namespace {
// Aligns a small patch of a degenerate target from `guess`, optionally with GNSS.
// Target Gaussians come from the exact normals (k-NN ties on a regular grid would give
// PCA normals a spurious tilt, i.e. weak information along the free directions).
template <typename P>
Eigen::Matrix4f
alignDegenerate(const typename pcl::PointCloud<P>::Ptr& tgt,
                const typename pcl::PointCloud<P>::Ptr& src,
                const Eigen::Matrix4f& guess,
                const Penalties& penalties)
{
  PenaltyIterativeClosestPoint<P, P> icp;
  configure<P>(icp);
  icp.setMaxCorrespondenceDistance(1.0);
  icp.setPenalties(penalties);
  icp.setInputSource(src);
  icp.setInputTarget(tgt);
  auto g = pcl::make_shared<PointGaussians>();
  for (const auto& p : *tgt)
    g->push_back(gaussianFromNormal(p.getNormalVector3fMap(), 1e-4, 1.0));
  icp.setTargetGaussians(g);
  pcl::PointCloud<P> out;
  icp.align(out, guess);
  EXPECT_TRUE(icp.hasConverged());
  return icp.getFinalTransformation();
}
} // namespace

TEST(PenaltyIcp, SinglePlaneWithAndWithoutGnss)
{
  using P = pcl::PointNormal;
  auto tgt = ppi_test::makePlane<P>(15, 0.25);
  auto src = ppi_test::makePlane<P>(5, 0.25);
  // Truth: identity. Guess: off in-plane (unobservable) and in height (observable).
  const Eigen::Matrix4f guess = makeTransform(0, 0, 0.1, {0.6, -0.4, 0.3});
  const Eigen::Matrix4f T = alignDegenerate<P>(tgt, src, guess, {});
  EXPECT_NEAR(T(2, 3), 0.0, 1e-3);         // height corrected by the plane
  EXPECT_NEAR(T(0, 3), guess(0, 3), 1e-3); // in-plane: left where it was
  EXPECT_NEAR(T(1, 3), guess(1, 3), 1e-3);
  EXPECT_NEAR(std::atan2(T(1, 0), T(0, 0)), 0.1, 1e-3);

  // With a GNSS penalty (antenna 1 m above the scan origin) the free directions go to
  // the GNSS position, within its covariance.
  const Eigen::Vector3d lever(0, 0, 1), fix(0.05, -0.03, 1.0);
  const Eigen::Vector3d sd(0.02, 0.02, 0.04);
  const Eigen::Matrix4f Tg = alignDegenerate<P>(
      tgt, src, guess, {makeGnssPenalty(fix, sd.cwiseAbs2().asDiagonal(), lever)});
  const Eigen::Vector3f antenna = (Tg * Eigen::Vector4f(0, 0, 1, 1)).head<3>();
  EXPECT_LT(std::abs(antenna.x() - fix.x()), 3 * sd.x());
  EXPECT_LT(std::abs(antenna.y() - fix.y()), 3 * sd.y());
  EXPECT_NEAR(Tg(2, 3), 0.0, 1e-2); // the plane still sets the height
}

TEST(PenaltyIcp, CorridorWithAndWithoutGnss)
{
  using P = pcl::PointNormal;
  auto tgt = ppi_test::makeCorridor<P>();
  auto src = pcl::make_shared<pcl::PointCloud<P>>();
  for (const auto& p : *tgt)
    if (std::abs(p.y) < 6)
      src->push_back(p);
  const Eigen::Matrix4f guess = makeTransform(0.01, 0.01, 0.02, {0.2, 1.5, 0.1});
  const Eigen::Matrix4f T = alignDegenerate<P>(tgt, src, guess, {});
  EXPECT_NEAR(T(0, 3), 0.0, 5e-3);
  EXPECT_NEAR(T(2, 3), 0.0, 5e-3);
  // Along the corridor: unobservable. Rotations are corrected about the scan centroid,
  // whose position along the corridor stays where the guess put it.
  Eigen::Vector4f c;
  pcl::compute3DCentroid(*src, c);
  c.w() = 1;
  EXPECT_NEAR((T * c).y(), (guess * c).y(), 1e-4);
  const Eigen::Vector3d sd(0.03, 0.03, 0.06);
  const Eigen::Matrix4f Tg = alignDegenerate<P>(
      tgt,
      src,
      guess,
      {makeGnssPenalty(
          {0, 0.04, 0}, sd.cwiseAbs2().asDiagonal(), Eigen::Vector3d::Zero())});
  EXPECT_LT(std::abs(Tg(1, 3) - 0.04), 3 * sd.y());
  EXPECT_NEAR(Tg(0, 3), 0.0, 5e-3);
}

TEST(PenaltyIcp, ScaleMovesTheBalanceBetweenGeometryAndGnss)
{
  using P = pcl::PointXYZ;
  auto tgt = ppi_test::makeScene<P>(0.01, 1);
  auto src = ppi_test::makeScene<P>(0.01, 2);
  // GNSS 10 cm off the geometric solution (identity), sigma 5 cm.
  const Eigen::Vector3d fix(0.1, 0, 0);
  const Penalties pen{makeGnssPenalty(fix, 0.0025 * Eigen::Matrix3d::Identity())};
  double previous = -1;
  for (double s : {1e5, 1e3, 1e1, 1e-1}) {
    PenaltyIterativeClosestPoint<P, P> icp;
    configure<P>(icp);
    icp.setScale(s);
    icp.setPenalties(pen);
    const Eigen::Matrix4f T
        = alignThroughBase<P>(icp, src, tgt, Eigen::Matrix4f::Identity());
    const double pulled = T(0, 3) / fix.x();
    EXPECT_GT(pulled, previous) << "s = " << s; // smaller s: GNSS weighs more
    previous = pulled;
  }
  EXPECT_GT(previous, 0.9);
}

class Kernels : public ::testing::TestWithParam<RobustKernelType>
{
};

TEST_P(Kernels, RecoverTransformWithOutliers)
{
  using P = pcl::PointXYZ;
  const Eigen::Matrix4f T_true = makeTransform(0.02, -0.01, 0.1, {0.3, -0.2, 0.1});
  auto tgt = ppi_test::makeScene<P>(0.01, 1);
  const auto src = ppi_test::clutteredScene(T_true); // 20 % clutter
  PenaltyIterativeClosestPoint<P, P> icp;
  configure<P>(icp);
  icp.setMaxCorrespondenceDistance(1.0);
  icp.setRobustKernel({GetParam(), 2.0});
  const Eigen::Matrix4f T
      = alignThroughBase<P>(icp, src, tgt, Eigen::Matrix4f::Identity());
  const auto [et, er] = poseError(T, T_true);
  EXPECT_LT(et, 0.03) << toString(GetParam());
  EXPECT_LT(er, 0.3 * kDeg) << toString(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Robust,
                         Kernels,
                         ::testing::Values(RobustKernelType::Huber,
                                           RobustKernelType::Cauchy,
                                           RobustKernelType::GemanMcClure,
                                           RobustKernelType::Welsch));

TEST(PenaltyIcp, BadInput)
{
  using P = pcl::PointXYZ;
  const Eigen::Matrix4f T_true = makeTransform(0, 0, 0.1, {0.3, 0.1, 0});
  auto tgt = ppi_test::makeScene<P>(0.0, 1);
  auto src = pcl::make_shared<pcl::PointCloud<P>>();
  pcl::transformPointCloud(
      *ppi_test::makeScene<P>(0.0, 2), *src, Eigen::Matrix4f(T_true.inverse()));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 200; ++i) {
    src->push_back(P(nan, 0, 0));
    src->push_back(P(0, inf, 0));
    tgt->push_back(P(nan, nan, nan));
    tgt->push_back(P(-inf, 1, 1));
  }
  src->is_dense = tgt->is_dense = false;
  {
    PenaltyIterativeClosestPoint<P, P> icp;
    configure<P>(icp);
    bool ok = false;
    const Eigen::Matrix4f T
        = alignThroughBase<P>(icp, src, tgt, Eigen::Matrix4f::Identity(), &ok);
    EXPECT_TRUE(ok);
    EXPECT_LT(poseError(T, T_true).first, 0.01); // NaN/Inf points ignored
  }
  for (std::size_t n : {std::size_t(0), std::size_t(5)}) {
    auto small = pcl::make_shared<pcl::PointCloud<P>>();
    for (std::size_t i = 0; i < n; ++i)
      small->push_back((*tgt)[i]);
    PenaltyIterativeClosestPoint<P, P> icp;
    configure<P>(icp);
    bool ok = true;
    const Eigen::Matrix4f guess = makeTransform(0, 0, 0, {1, 2, 3});
    const Eigen::Matrix4f T = alignThroughBase<P>(icp, src, small, guess, &ok);
    EXPECT_FALSE(ok) << n << " target points";
    EXPECT_TRUE(T.isApprox(guess)) << "a failed align reports the guess";
  }
  {
    // Caller-supplied Gaussians of the wrong size are refused.
    PenaltyIterativeClosestPoint<P, P> icp;
    configure<P>(icp);
    icp.setInputSource(src);
    icp.setInputTarget(tgt);
    icp.setTargetGaussians(pcl::make_shared<PointGaussians>(10));
    pcl::PointCloud<P> out;
    icp.align(out);
    EXPECT_FALSE(icp.hasConverged());
  }
  EXPECT_THROW(makeGnssPenalty({0, 0, 0}, -Eigen::Matrix3d::Identity()),
               std::invalid_argument);
}
