// TransformationEstimationPointToGaussian: equivalence with PCL's point-to-plane LLS,
// numerical Jacobians, penalties alone, anisotropic pull, degenerate geometry.
#include "surfaces.h"

#include <pcl_penalty_icp/transformation_estimation_point_to_gaussian.h>

#include <pcl/common/centroid.h>
#include <pcl/registration/transformation_estimation_point_to_plane_lls.h>

#include <gtest/gtest.h>

using namespace pcl_penalty_icp;
using ppi_test::makeTransform;

namespace {

template <typename PointT>
pcl::Correspondences
identityCorrespondences(std::size_t n)
{
  pcl::Correspondences c;
  for (std::size_t i = 0; i < n; ++i)
    c.emplace_back(static_cast<int>(i), static_cast<int>(i), 0.0f);
  return c;
}

// Iterates one estimator with fixed correspondences from the original source.
template <typename Est, typename PointT, typename Scalar>
Eigen::Matrix<Scalar, 4, 4>
iterate(const Est& est,
        const pcl::PointCloud<PointT>& src,
        const pcl::PointCloud<PointT>& tgt,
        const pcl::Correspondences& corr,
        Eigen::Matrix<Scalar, 4, 4> T,
        int iterations,
        const std::function<void(const Eigen::Matrix<Scalar, 4, 4>&)>& before = {})
{
  pcl::PointCloud<PointT> moved;
  for (int it = 0; it < iterations; ++it) {
    pcl::transformPointCloud(src, moved, T);
    if (before)
      before(T);
    Eigen::Matrix<Scalar, 4, 4> inc;
    est.estimateRigidTransformation(moved, tgt, corr, inc);
    T = inc * T;
  }
  return T;
}

} // namespace

TEST(PointToGaussianEstimator, PointToPlaneReproducesPclLLS)
{
  auto tgt = ppi_test::makeScene<pcl::PointNormal>(0.0, 1);
  // Source: the target seen from another pose, with noise, so the optimum is not exact.
  auto noisy = ppi_test::makeScene<pcl::PointNormal>(0.02, 2);
  const Eigen::Matrix4d T_true
      = makeTransform(0.02, -0.03, 0.08, {0.3, -0.2, 0.1}).cast<double>();
  pcl::PointCloud<pcl::PointNormal> src;
  pcl::transformPointCloud(*noisy, src, Eigen::Matrix4d(T_true.inverse()));
  const auto corr = identityCorrespondences<pcl::PointNormal>(src.size());

  pcl::registration::TransformationEstimationPointToPlaneLLS<pcl::PointNormal,
                                                             pcl::PointNormal,
                                                             double>
      lls;
  TransformationEstimationPointToGaussian<pcl::PointNormal, pcl::PointNormal, double>
      ours;
  ours.setCostMode(CostMode::PointToPlane);
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  const Eigen::Matrix4d T_lls = iterate(lls, src, *tgt, corr, I, 15);
  const Eigen::Matrix4d T_ours = iterate(ours, src, *tgt, corr, I, 15);
  EXPECT_LT((T_lls - T_ours).cwiseAbs().maxCoeff(), 1e-6) << T_lls << "\n\n" << T_ours;
  const auto [et, er] = ppi_test::poseError(T_ours.cast<float>(), T_true.cast<float>());
  EXPECT_LT(et, 0.01);
  EXPECT_LT(er, 0.002);
}

TEST(PointToGaussianEstimator, AllOverloadsAgree)
{
  auto tgt = ppi_test::makeScene<pcl::PointXYZ>(0.0, 1);
  pcl::PointCloud<pcl::PointXYZ> src;
  pcl::transformPointCloud(
      *tgt, src, makeTransform(0.01, 0.02, -0.03, {0.1, 0.2, -0.1}));
  auto g = pcl::make_shared<PointGaussians>();
  computePointGaussians<pcl::PointXYZ>(tgt, GaussianEstimationParams(), *g);
  TransformationEstimationPointToGaussian<pcl::PointXYZ, pcl::PointXYZ> est;
  est.setCostMode(CostMode::PointToGaussian);
  est.setTargetGaussians(g);
  pcl::Indices idx(src.size());
  std::iota(idx.begin(), idx.end(), 0);
  Eigen::Matrix4f a, b, c, d;
  est.estimateRigidTransformation(src, *tgt, a);
  est.estimateRigidTransformation(src, idx, *tgt, b);
  est.estimateRigidTransformation(src, idx, *tgt, idx, c);
  est.estimateRigidTransformation(
      src, *tgt, identityCorrespondences<pcl::PointXYZ>(src.size()), d);
  EXPECT_TRUE(a.isApprox(b, 1e-6f));
  EXPECT_TRUE(a.isApprox(c, 1e-6f));
  EXPECT_TRUE(a.isApprox(d, 1e-6f));
  EXPECT_FALSE(a.isApprox(Eigen::Matrix4f::Identity(), 1e-4f));
  // Size mismatch: identity and an error, no crash.
  pcl::Indices shorter(idx.begin(), idx.end() - 1);
  est.estimateRigidTransformation(src, shorter, *tgt, idx, a);
  EXPECT_TRUE(a.isIdentity());
}

TEST(PointToGaussianEstimator, JacobianRowsMatchFiniteDifferences)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 5);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng)), q(u(rng), u(rng), u(rng)),
        c(u(rng), u(rng), u(rng));
    const Eigen::Vector3d n = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    auto r = [&](const Vector6d& x) {
      const Eigen::Matrix4d T = NormalEquations::incrementToTransform(x, c);
      const Eigen::Vector3d pm = (T * p.homogeneous()).head<3>();
      return n.dot(q - pm);
    };
    const Vector6d J = NormalEquations::jacobian(p, n, c);
    for (int i = 0; i < 6; ++i) {
      Vector6d h = Vector6d::Zero();
      h(i) = 1e-6;
      const double num = (r(h) - r(-h)) / 2e-6;
      EXPECT_NEAR(-J(i), num, 1e-6) << "component " << i;
    }
  }
}

class CostJacobian : public ::testing::TestWithParam<CostMode>
{
};

TEST_P(CostJacobian, HessianAndStepMatchNumericalCost)
{
  auto tgt = ppi_test::makeScene<pcl::PointXYZ>(0.01, 5, 0.5);
  pcl::PointCloud<pcl::PointXYZ> src;
  pcl::transformPointCloud(
      *tgt, src, makeTransform(0.01, -0.01, 0.02, {0.05, -0.04, 0.03}));
  auto g = pcl::make_shared<PointGaussians>();
  computePointGaussians<pcl::PointXYZ>(tgt, GaussianEstimationParams(), *g);
  using Est = TransformationEstimationPointToGaussian<pcl::PointXYZ, pcl::PointXYZ>;
  Est est;
  est.setCostMode(GetParam());
  est.setTargetGaussians(g);
  est.setSourcePointVariance(0.01 * 0.01);
  const Eigen::Matrix3d cov = Eigen::Vector3d(0.02, 0.03, 0.05).asDiagonal();
  est.setPenalties(pcl::make_shared<Penalties>(
      Penalties{Penalty({1, 2, 3}, {1.1, 2.05, 2.9}, cov),
                Penalty({-4, 0, 1}, {-4, 0.2, 1.1}, cov),
                Penalty::direction({0, 0, -10}, {0.2, -0.1, -10}, 0.5 * cov)}));
  const auto corr = identityCorrespondences<pcl::PointXYZ>(src.size());

  Eigen::Matrix4f inc;
  est.estimateRigidTransformation(src, *tgt, corr, inc);
  const EstimateDiagnostics d = est.getLastDiagnostics();
  const Eigen::Vector3d c = d.centre;
  auto J = [&](const Vector6d& x) {
    return est.computeCost(
        src, *tgt, corr, NormalEquations::incrementToTransform(x, c));
  };
  EXPECT_NEAR(J(Vector6d::Zero()), d.cost, 1e-9 * d.cost);
  // Numerical gradient and Hessian of the cost at x = 0.
  const double h = 1e-5;
  Vector6d grad;
  Matrix6d H;
  for (int i = 0; i < 6; ++i) {
    Vector6d ei = Vector6d::Zero();
    ei(i) = h;
    grad(i) = (J(ei) - J(-ei)) / (2 * h);
    for (int j = 0; j < 6; ++j) {
      Vector6d ej = Vector6d::Zero();
      ej(j) = h;
      H(i, j) = (J(ei + ej) - J(ei - ej) - J(-ei + ej) + J(-ei - ej)) / (4 * h * h);
    }
  }
  // Gauss-Newton: J(x) ~ J0 - 2 g.x + x^T H x; exact for the linearised residuals up
  // to the curvature of the rotation (small at these residuals).
  const double hs = d.hessian.cwiseAbs().maxCoeff();
  EXPECT_LT((0.5 * H - d.hessian).cwiseAbs().maxCoeff(), 2e-2 * hs)
      << "numeric\n"
      << 0.5 * H << "\nanalytic\n"
      << d.hessian;
  // The step solves H x = g = -grad / 2.
  const Eigen::Matrix4d T = inc.cast<double>();
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const Eigen::AngleAxisd aa(R);
  Vector6d x;
  x.head<3>() = aa.angle() * aa.axis();
  x.tail<3>() = T.topRightCorner<3, 1>() - c + R * c;
  const Vector6d lhs = d.hessian * x, rhs = -0.5 * grad;
  EXPECT_LT((lhs - rhs).norm(), 2e-2 * rhs.norm()) << lhs.transpose() << "\n"
                                                   << rhs.transpose();
  EXPECT_EQ(d.rank, 6);
  EXPECT_EQ(d.penalties, 3u);
  EXPECT_EQ(d.correspondences, src.size());
}

INSTANTIATE_TEST_SUITE_P(Modes,
                         CostJacobian,
                         ::testing::Values(CostMode::PointToPlane,
                                           CostMode::PointToGaussian,
                                           CostMode::GaussianToGaussian));

namespace {
// Runs the estimator on penalties alone (no correspondences) from pose T.
Eigen::Matrix4d
solvePenaltiesOnly(const Penalties& ps, Eigen::Matrix4d T, int iterations, int* rank)
{
  TransformationEstimationPointToGaussian<pcl::PointXYZ, pcl::PointXYZ, double> est;
  est.setPenalties(pcl::make_shared<Penalties>(ps));
  pcl::PointCloud<pcl::PointXYZ> empty;
  for (int i = 0; i < iterations; ++i) {
    est.setCurrentTransformation(T);
    Eigen::Matrix4d inc;
    est.estimateRigidTransformation(empty, empty, pcl::Correspondences(), inc);
    T = inc * T;
    *rank = est.getLastDiagnostics().rank;
  }
  return T;
}
} // namespace

TEST(PointToGaussianEstimator, ThreePenaltiesRecoverFullPose)
{
  Eigen::Affine3d A = Eigen::Translation3d(30, -12, 4)
                      * Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitZ())
                      * Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY())
                      * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX());
  const Eigen::Matrix4d T_true = A.matrix(); // double: exactly rigid
  const Eigen::Vector3d p[3] = {{0, 0, 1}, {0, 0, -9}, {10, 0, 1}};
  Penalties ps;
  for (const auto& pk : p)
    ps.emplace_back((T_true * pk.homogeneous()).head<3>(),
                    pk,
                    Eigen::Vector3d(1e-4, 2e-4, 4e-4).asDiagonal());
  int rank = 0;
  const Eigen::Matrix4d T = solvePenaltiesOnly(
      ps, ppi_test::makeTransformD(0, 0, 0.5, {28, -10, 3}), 20, &rank);
  EXPECT_EQ(rank, 6);
  EXPECT_LT((T - T_true).cwiseAbs().maxCoeff(), 1e-9) << T;
}

TEST(PointToGaussianEstimator, OnePenaltyFixesPositionOnly)
{
  const Eigen::Matrix4d T0 = ppi_test::makeTransformD(0.05, 0.1, 0.4, {3, 4, 5});
  const Eigen::Vector3d lever(0.5, 0.2, 1.0), antenna(10, 20, 2);
  Penalties ps{makeGnssPenalty(antenna, 1e-3 * Eigen::Matrix3d::Identity(), lever)};
  int rank = 0;
  const Eigen::Matrix4d T = solvePenaltiesOnly(ps, T0, 10, &rank);
  EXPECT_EQ(rank, 3);
  EXPECT_LT(((T * lever.homogeneous()).head<3>() - antenna).norm(), 1e-9);
  // Orientation is unconstrained: left exactly where it was.
  EXPECT_LT((T.topLeftCorner<3, 3>() - T0.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(),
            1e-12);
}

TEST(PointToGaussianEstimator, GnssAndCorrelatedAttitudeRecoverFullPose)
{
  // One GNSS point and the two attitude directions: position from the fix, rotation
  // from the IMU, each exactly, even with a poor (3 m) fix.
  const Eigen::Matrix4d T_true
      = ppi_test::makeTransformD(0.05, -0.2, 0.9, {30, -12, 4});
  const Eigen::Matrix3d R = T_true.topLeftCorner<3, 3>();
  const Eigen::Vector3d lever(-0.8, 0, 0.4);
  const Eigen::Vector3d antenna = (T_true * lever.homogeneous()).head<3>();
  const Penalties ps = makeGnssAttitudePenalties(
      antenna, Eigen::Vector3d(9, 9, 16).asDiagonal(), lever, Eigen::Quaterniond(R));
  int rank = 0;
  const Eigen::Matrix4d T = solvePenaltiesOnly(
      ps, ppi_test::makeTransformD(0, 0, 0.5, {28, -10, 3}), 20, &rank);
  EXPECT_EQ(rank, 6);
  EXPECT_LT((T - T_true).cwiseAbs().maxCoeff(), 1e-9) << T;
  // The directions alone fix the rotation and leave the translation where it was.
  const Penalties dirs(ps.begin() + 1, ps.end());
  const Eigen::Matrix4d T0 = ppi_test::makeTransformD(0, 0, 0.5, {28, -10, 3});
  const Eigen::Matrix4d Td = solvePenaltiesOnly(dirs, T0, 20, &rank);
  EXPECT_EQ(rank, 3);
  EXPECT_LT((Td.topLeftCorner<3, 3>() - R).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(PointToGaussianEstimator, AnisotropicPenaltyPullsHardestOnItsCertainAxis)
{
  auto tgt = ppi_test::makeScene<pcl::PointXYZ>(0.0, 1, 0.5);
  const auto corr = identityCorrespondences<pcl::PointXYZ>(tgt->size());
  auto g = pcl::make_shared<PointGaussians>();
  computePointGaussians<pcl::PointXYZ>(tgt, GaussianEstimationParams(), *g);
  TransformationEstimationPointToGaussian<pcl::PointXYZ, pcl::PointXYZ, double> est;
  est.setTargetGaussians(g);
  // GNSS disagrees with the geometry by 5 cm on every axis; certain only along x.
  const Eigen::Vector3d offset(0.05, 0.05, 0.05);
  est.setPenalties(pcl::make_shared<Penalties>(Penalties{
      makeGnssPenalty(offset, Eigen::Vector3d(1e-4, 1.0, 1.0).asDiagonal())}));
  const Eigen::Matrix4d T = iterate<decltype(est), pcl::PointXYZ, double>(
      est,
      *tgt,
      *tgt,
      corr,
      Eigen::Matrix4d::Identity(),
      10,
      [&](const Eigen::Matrix4d& Tc) { est.setCurrentTransformation(Tc); });
  const Eigen::Vector3d moved = T.topRightCorner<3, 1>();
  EXPECT_GT(moved.x(), 0.8 * offset.x());
  EXPECT_LT(std::abs(moved.y()), 0.25 * offset.y());
  EXPECT_LT(std::abs(moved.z()), 0.25 * offset.z());
  EXPECT_GT(moved.x(), 4 * std::abs(moved.y()));
  EXPECT_GT(moved.x(), 4 * std::abs(moved.z()));
}

TEST(PointToGaussianEstimator, PlaneLeavesUnconstrainedDirections)
{
  auto tgt = ppi_test::makePlane<pcl::PointXYZ>(5, 0.25);
  const Eigen::Matrix4f T0 = makeTransform(0.01, -0.02, 0.3, {0.4, -0.3, 0.2});
  pcl::PointCloud<pcl::PointXYZ> src;
  pcl::transformPointCloud(*tgt, src, T0);
  auto g = pcl::make_shared<PointGaussians>();
  computePointGaussians<pcl::PointXYZ>(tgt, GaussianEstimationParams(), *g);
  TransformationEstimationPointToGaussian<pcl::PointXYZ, pcl::PointXYZ> est;
  est.setTargetGaussians(g);
  Eigen::Matrix4f inc;
  est.estimateRigidTransformation(
      src, *tgt, identityCorrespondences<pcl::PointXYZ>(src.size()), inc);
  EXPECT_EQ(est.getLastDiagnostics().rank, 3);
  // One step is exact for a plane; in-plane translation and yaw are untouched: the
  // rotation is about the centroid, which moves only along the normal.
  pcl::PointCloud<pcl::PointXYZ> out;
  pcl::transformPointCloud(src, out, inc);
  double max_z = 0;
  Eigen::Vector4f c_src, c_out;
  pcl::compute3DCentroid(src, c_src);
  pcl::compute3DCentroid(out, c_out);
  for (const auto& p : out)
    max_z = std::max(max_z, std::abs(static_cast<double>(p.z)));
  EXPECT_LT(max_z, 2e-3);
  EXPECT_NEAR(c_out.x(), c_src.x(), 1e-4);
  EXPECT_NEAR(c_out.y(), c_src.y(), 1e-4);
  const Eigen::AngleAxisf aa(Eigen::Matrix3f(inc.topLeftCorner<3, 3>()));
  EXPECT_NEAR(aa.angle() * aa.axis().z(), 0.0, 1e-6); // no rotation about the normal
}

TEST(PointToGaussianEstimator, PerPointWeights)
{
  auto tgt = ppi_test::makeScene<pcl::PointXYZ>(0.01, 1, 0.5);
  pcl::PointCloud<pcl::PointXYZ> src;
  pcl::transformPointCloud(
      *tgt, src, makeTransform(0.01, 0.0, 0.02, {0.1, -0.1, 0.05}));
  auto g = pcl::make_shared<PointGaussians>();
  computePointGaussians<pcl::PointXYZ>(tgt, GaussianEstimationParams(), *g);
  TransformationEstimationPointToGaussian<pcl::PointXYZ, pcl::PointXYZ, double> est;
  est.setTargetGaussians(g);
  const auto all = identityCorrespondences<pcl::PointXYZ>(src.size());
  pcl::Correspondences even;
  auto w = pcl::make_shared<std::vector<float>>(src.size(), 0.0f);
  for (std::size_t i = 0; i < src.size(); i += 2) {
    even.push_back(all[i]);
    (*w)[i] = 1.0f;
  }
  Eigen::Matrix4d only_even, weighted, unweighted;
  est.estimateRigidTransformation(src, *tgt, even, only_even);
  est.estimateRigidTransformation(src, *tgt, all, unweighted);
  est.setSourceWeights(w); // weight 0 on odd points == leaving them out
  est.estimateRigidTransformation(src, *tgt, all, weighted);
  EXPECT_LT((weighted - only_even).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((weighted - unweighted).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(est.getLastDiagnostics().correspondences, even.size());
}
