// Weighting::Information (issue #13): the point term and the penalties weighted by
// their own variances. A GNSS fix moves a degenerate registration along its free
// direction and barely moves a well-constrained one; the pose covariance from the
// final Hessian matches a Monte-Carlo; N_eff deflation; parsing and the Paper default.
#include "icp_test_util.h"
#include "surfaces.h"

#include <pcl_penalty_icp/penalty_icp.h>
#include <pcl_penalty_icp/pose_covariance.h>
#include <pcl_penalty_icp/transformation_estimation_point_to_gaussian.h>
#include <pcl_penalty_icp/weighting.h>

#include <pcl/kdtree/kdtree_flann.h>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <tuple>

using namespace pcl_penalty_icp;
using ppi_test::makeTransformD;

namespace {
using P = pcl::PointXYZ;
using Cloud = pcl::PointCloud<P>;

// Appends n points drawn uniformly on the square patch (centre, unit normal,
// half-size), each moved by N(0, sigma^2) along the normal.
void
samplePatch(Cloud& cloud,
            const Eigen::Vector3d& centre,
            const Eigen::Vector3d& normal,
            double half,
            int n,
            double sigma,
            std::mt19937& rng)
{
  const Eigen::Vector3d nn = normal.normalized();
  const Eigen::Vector3d u = nn.unitOrthogonal();
  const Eigen::Vector3d v = nn.cross(u);
  std::uniform_real_distribution<double> uni(-half, half);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    // One draw per statement: the operands of + (and a call's arguments) are
    // evaluated in an unspecified order, which gcc and clang do differently.
    const double a = uni(rng);
    const double b = uni(rng);
    const double c = gauss(rng);
    const Eigen::Vector3d p = centre + a * u + b * v + sigma * c * nn;
    cloud.push_back(P(static_cast<float>(p.x()),
                      static_cast<float>(p.y()),
                      static_cast<float>(p.z())));
  }
}

// Appends n points uniform on the axis-aligned rectangle [lo, hi] (one extent zero),
// noise sigma along that axis.
void
sampleRect(Cloud& cloud,
           const Eigen::Vector3d& lo,
           const Eigen::Vector3d& hi,
           double density,
           double sigma,
           std::mt19937& rng)
{
  const Eigen::Vector3d ext = hi - lo;
  int flat = 0;
  ext.cwiseAbs().minCoeff(&flat);
  double area = 1.0;
  for (int i = 0; i < 3; ++i)
    if (i != flat)
      area *= ext(i);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, sigma);
  const int n = static_cast<int>(std::lround(area * density));
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i)
      p(i) = lo(i) + uni(rng) * ext(i);
    p(flat) += gauss(rng);
    cloud.push_back(P(static_cast<float>(p.x()),
                      static_cast<float>(p.y()),
                      static_cast<float>(p.z())));
  }
}

Cloud::Ptr
transformed(const Cloud& in, const Eigen::Matrix4d& T)
{
  auto out = pcl::make_shared<Cloud>();
  pcl::transformPointCloud(in, *out, T);
  return out;
}

// A corridor along x (|x| <= half_length): floor z = 0 and walls y = +-1.5 up to
// 2.5 m; nothing fixes x.
Cloud::Ptr
corridorAlongX(double half_length, double sigma, unsigned seed)
{
  std::mt19937 rng(seed);
  auto c = pcl::make_shared<Cloud>();
  const double L = half_length;
  sampleRect(*c, {-L, -1.5, 0}, {L, 1.5, 0}, 30, sigma, rng);
  sampleRect(*c, {-L, -1.5, 0}, {L, -1.5, 2.5}, 30, sigma, rng);
  sampleRect(*c, {-L, 1.5, 0}, {L, 1.5, 2.5}, 30, sigma, rng);
  return c;
}

// A 10 x 8 x 3 m box room: floor, ceiling and four walls.
Cloud::Ptr
boxRoom(double sigma, unsigned seed)
{
  std::mt19937 rng(seed);
  auto c = pcl::make_shared<Cloud>();
  const double d = 25;
  sampleRect(*c, {-5, -4, 0}, {5, 4, 0}, d, sigma, rng);
  sampleRect(*c, {-5, -4, 3}, {5, 4, 3}, d, sigma, rng);
  sampleRect(*c, {-5, -4, 0}, {5, -4, 3}, d, sigma, rng);
  sampleRect(*c, {-5, 4, 0}, {5, 4, 3}, d, sigma, rng);
  sampleRect(*c, {-5, -4, 0}, {-5, 4, 3}, d, sigma, rng);
  sampleRect(*c, {5, -4, 0}, {5, 4, 3}, d, sigma, rng);
  return c;
}

struct Registered
{
  Eigen::Matrix4d T;
  Eigen::Matrix3d position_covariance;
  std::size_t n_eff = 0, m = 0; ///< of the last estimate
  PointGaussiansConstPtr gaussians;
};

Registered
registerPair(const Cloud::Ptr& src,
             const Cloud::Ptr& tgt,
             const Eigen::Matrix4d& guess,
             Weighting weighting,
             const Penalties& penalties,
             const InformationWeighting& information = {},
             double max_distance = 0.5,
             const PointGaussiansConstPtr& gaussians = nullptr)
{
  PenaltyIterativeClosestPoint<P, P> icp;
  ppi_test::configure<P>(icp);
  // One thread: on a loaded 2-core machine the wake-ups cost more than these small
  // clouds (the Monte-Carlo runs 100 registrations).
  Parallelism one;
  one.threads = 1;
  icp.setParallelism(one);
  icp.setMaxCorrespondenceDistance(max_distance);
  icp.setWeighting(weighting);
  icp.setInformationWeighting(information);
  icp.setPenalties(penalties);
  icp.setInputSource(src);
  icp.setInputTarget(tgt);
  if (gaussians)
    icp.setTargetGaussians(gaussians);
  Cloud out;
  icp.align(out, guess.cast<float>());
  EXPECT_TRUE(icp.hasConverged());

  const auto& d = icp.getEstimator()->getLastDiagnostics();
  return {icp.getFinalTransformation().cast<double>(),
          icp.getPositionCovariance(),
          d.effective_correspondences,
          d.correspondences,
          icp.getTargetGaussians()};
}

pcl::Correspondences
identityCorrespondences(std::size_t n)
{
  pcl::Correspondences c;
  for (std::size_t i = 0; i < n; ++i)
    c.emplace_back(static_cast<int>(i), static_cast<int>(i), 0.0f);
  return c;
}
} // namespace

TEST(Weighting, ParseToStringAndValidate)
{
  EXPECT_EQ(parseWeighting("information"), Weighting::Information);
  EXPECT_EQ(parseWeighting("Information"), Weighting::Information);
  EXPECT_EQ(parseWeighting("PAPER"), Weighting::Paper);
  for (Weighting w : {Weighting::Information, Weighting::Paper})
    EXPECT_EQ(parseWeighting(toString(w)), w);
  try {
    parseWeighting("informative");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("informative"), std::string::npos) << what;
    EXPECT_NE(what.find("information, paper"), std::string::npos) << what;
  }
  EXPECT_THROW(parseWeighting(""), std::invalid_argument);

  EXPECT_NO_THROW(InformationWeighting{}.validate());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -0.01, 10.5, nan, inf}) {
    InformationWeighting w;
    w.range_sigma = bad;
    try {
      w.validate();
      ADD_FAILURE() << "range_sigma " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("range_sigma"), std::string::npos);
    }
  }
  for (double bad : {1000.5, nan, inf, -inf}) {
    InformationWeighting w;
    w.correlation_length = bad;
    try {
      w.validate();
      ADD_FAILURE() << "correlation_length " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("correlation_length"), std::string::npos);
    }
  }
  for (double ok : {0.0, -1.0, 1000.0}) { // <= 0: no deflation
    InformationWeighting w;
    w.correlation_length = ok;
    EXPECT_NO_THROW(w.validate()) << ok;
  }

  // The setters refuse invalid values and keep the previous ones.
  PenaltyIterativeClosestPoint<P, P> icp;
  TransformationEstimationPointToGaussian<P, P> est;
  InformationWeighting good;
  good.range_sigma = 0.05;
  icp.setInformationWeighting(good);
  est.setInformationWeighting(good);
  InformationWeighting bad;
  bad.range_sigma = -1;
  EXPECT_THROW(icp.setInformationWeighting(bad), std::invalid_argument);
  EXPECT_THROW(est.setInformationWeighting(bad), std::invalid_argument);
  EXPECT_EQ(icp.getInformationWeighting().range_sigma, 0.05);
  EXPECT_EQ(est.getInformationWeighting().range_sigma, 0.05);
}

// The library default stays the paper's weighting, bit for bit.
TEST(Weighting, PaperIsTheDefaultAndUnchanged)
{
  EXPECT_EQ((TransformationEstimationPointToGaussian<P, P>().getWeighting()),
            Weighting::Paper);
  EXPECT_EQ((PenaltyIterativeClosestPoint<P, P>().getWeighting()), Weighting::Paper);

  auto tgt = ppi_test::makeScene<P>(0.01, 1);
  auto src = ppi_test::offsetScene();
  const Penalties pen{
      makeGnssPenalty({0.1, 0, 0}, 0.0025 * Eigen::Matrix3d::Identity())};
  std::vector<Eigen::Matrix4f> T;
  for (int run = 0; run < 3; ++run) {
    PenaltyIterativeClosestPoint<P, P> icp;
    ppi_test::configure<P>(icp);
    icp.setPenalties(pen);
    if (run == 1)
      icp.setWeighting(Weighting::Paper);
    if (run == 2)
      icp.setWeighting(Weighting::Information);
    icp.setInputSource(src);
    icp.setInputTarget(tgt);
    Cloud out;
    icp.align(out);
    ASSERT_TRUE(icp.hasConverged());
    T.push_back(icp.getFinalTransformation());
    const auto& d = icp.getEstimator()->getLastDiagnostics();
    if (run < 2)
      EXPECT_EQ(d.effective_correspondences, d.correspondences);
    else
      EXPECT_LT(d.effective_correspondences, d.correspondences / 10);
  }
  for (int i = 0; i < 16; ++i)
    EXPECT_EQ(T[0](i), T[1](i)) << i;
  EXPECT_GT((T[2] - T[0]).cwiseAbs().maxCoeff(), 1e-3f); // the GNSS weighs less
}

// Degenerate scene: a corridor along x. The GNSS fix, 0.5 m ahead along x, moves the
// pose along x (nothing else constrains it) and not across.
TEST(Weighting, CorridorFollowsTheFixAlongItsFreeDirection)
{
  auto tgt = corridorAlongX(20, 0.01, 1);
  auto src = corridorAlongX(8, 0.01, 2); // truth: identity
  const Eigen::Vector3d lever(0, 0, 1);
  const double sd = 0.02;
  const Eigen::Vector3d fix = lever + Eigen::Vector3d(0.5, 0, 0);
  const Penalties pen{
      makeGnssPenalty(fix, sd * sd * Eigen::Matrix3d::Identity(), lever)};
  const Eigen::Matrix4d guess = makeTransformD(0.005, -0.005, 0.01, {0.1, 0.05, 0.05});
  for (Weighting w : {Weighting::Information, Weighting::Paper}) {
    const Registered r = registerPair(src, tgt, guess, w, pen);
    const Eigen::Vector3d t = r.T.topRightCorner<3, 1>();
    std::cout << "[ corridor ] " << toString(w) << ": x " << t.x() << " y " << t.y()
              << " z " << t.z() << " m (fix at x = 0.5); N_eff " << r.n_eff << " of M "
              << r.m << "\n";
    EXPECT_GT(t.x(), 0.9 * 0.5) << toString(w);
    EXPECT_LT(t.x(), 0.5 + 3 * sd) << toString(w);
    EXPECT_NEAR(t.y(), 0.0, 0.01) << toString(w);
    EXPECT_NEAR(t.z(), 0.0, 0.01) << toString(w);
    if (w == Weighting::Information) {
      // Along x the fix informs (nearly) alone: the origin's x sigma is the fix's;
      // across, the walls and the floor do better than the fix.
      EXPECT_NEAR(std::sqrt(r.position_covariance(0, 0)), sd, 0.1 * sd);
      EXPECT_LT(std::sqrt(r.position_covariance(1, 1)), 0.5 * sd);
      EXPECT_LT(std::sqrt(r.position_covariance(2, 2)), 0.5 * sd);
    }
  }
  // Without the fix, x is nearly free: only the PCA normals' noise tilts inform it.
  const Registered alone
      = registerPair(src, tgt, guess, Weighting::Information, Penalties{});
  EXPECT_TRUE(alone.position_covariance.allFinite());
  EXPECT_GT(alone.position_covariance(0, 0), 100 * alone.position_covariance(1, 1));
  EXPECT_GT(alone.position_covariance(0, 0), 0.05 * 0.05);
  // With the exact normals it is free: the documented huge variance, not NaN.
  auto exact = pcl::make_shared<PointGaussians>();
  for (const auto& p : *tgt)
    exact->push_back(gaussianFromNormal(std::abs(p.z) < 0.05 ? Eigen::Vector3f::UnitZ()
                                                             : Eigen::Vector3f::UnitY(),
                                        1e-4,
                                        1.0));
  const Registered free_x = registerPair(
      src, tgt, guess, Weighting::Information, Penalties{}, {}, 0.5, exact);
  ASSERT_TRUE(free_x.position_covariance.allFinite());
  EXPECT_NEAR(free_x.position_covariance(0, 0),
              kUnconstrainedVariance,
              1e-3 * kUnconstrainedVariance);
  EXPECT_LT(free_x.position_covariance(1, 1), 1e-4);
}

// Well-constrained scene: a box room. A 2 cm GNSS fix off the truth by 2 cm (and by
// 10 cm) barely moves the pose under Information; the paper's weighting (the fix
// weighs as much as the whole scan) moves it a large part of the way.
TEST(Weighting, WellConstrainedRoomBarelyMovesForTheFix)
{
  const Eigen::Matrix4d T_true = makeTransformD(0.01, -0.02, 0.3, {0.5, -0.3, 1.5});
  auto tgt = boxRoom(0.01, 1);
  auto src = transformed(*boxRoom(0.01, 2), T_true.inverse());
  const Eigen::Vector3d lever(0.2, 0, 0.5);
  const Eigen::Vector3d antenna = (T_true * lever.homogeneous()).head<3>();
  const double sd = 0.02;
  const Eigen::Vector3d dir = Eigen::Vector3d(1, 1, 1).normalized();
  std::vector<double> information_moved, paper_moved;
  for (Weighting w : {Weighting::Information, Weighting::Paper}) {
    const Eigen::Vector3d alone
        = registerPair(src, tgt, T_true, w, {}).T.topRightCorner<3, 1>();
    for (double offset : {0.02, 0.10}) {
      const Penalties pen{makeGnssPenalty(
          antenna + offset * dir, sd * sd * Eigen::Matrix3d::Identity(), lever)};
      const Eigen::Vector3d with
          = registerPair(src, tgt, T_true, w, pen).T.topRightCorner<3, 1>();
      const double moved = (with - alone).norm();
      std::cout << "[ room ] " << toString(w) << ": fix off by " << offset
                << " m moves the pose " << moved * 1000 << " mm\n";
      if (w == Weighting::Information) {
        EXPECT_LT(moved, 0.01);
        EXPECT_LT(moved, 0.1 * offset);
        information_moved.push_back(moved);
      } else {
        EXPECT_GT(moved, 0.3 * offset);
        EXPECT_GT(moved, 5 * information_moved.at(paper_moved.size()));
        paper_moved.push_back(moved);
      }
    }
  }
}

// The predicted covariance of the scan origin (getPositionCovariance, from the final
// Hessian) against the spread of the registered origin over 100 noise draws.
//
// Scene: eight 3 x 3 m planar patches with random orientations around the sensor;
// target (1000 points a patch) and scan (300) drawn anew each run, both with 2 cm of
// noise along the normal (the same lidar made the map). The target Gaussians are the
// true planes' (l1 = sigma^2). No deflation (correlation_length 0): the simulated
// noise is independent.
//
// The residual n1^T (q - p) of a correspondence carries the scan point's noise and
// the target point's own: the model sigma^2 = l1 + range_sigma^2 counts the latter
// through l1. What the model leaves out, measured below and checked to account for
// the excess: scan points that share a nearest target point share its noise
// (sum n_j^2 / sum n_j = 1.39), so the residual variance is (1 + 1.39) sigma^2
// against the model's 2 sigma^2: 1.20. It belongs to the map, not to the
// registration: in the mapper the deflation (correlation_length) covers correlated map
// errors more broadly.
//
// With the library's PCA Gaussians (k = 20) instead, the spread on this scene is 1.9
// times the prediction (200 runs; 1.3 on another scene of the kind): the PCA's l1 is
// 0.84 sigma^2, and the normals' estimation error, which the model does not carry,
// adds errors correlated over a patch, largest along the scene's weakest direction.
TEST(Weighting, PositionCovarianceMatchesMonteCarlo)
{
  const Eigen::Matrix4d T_true = makeTransformD(0.1, -0.05, 0.7, {3, -2, 1});
  const double sigma = 0.02;
  const std::array<Eigen::Vector3d, 8> centres = {Eigen::Vector3d(8, 0, 0),
                                                  Eigen::Vector3d(-7, 2, 1),
                                                  Eigen::Vector3d(0, 8, -1),
                                                  Eigen::Vector3d(1, -8, 2),
                                                  Eigen::Vector3d(0, 0, 7),
                                                  Eigen::Vector3d(2, 1, -6),
                                                  Eigen::Vector3d(5, 5, 3),
                                                  Eigen::Vector3d(-5, -5, -3)};
  std::array<Eigen::Vector3d, 8> normals;
  std::mt19937 geometry(7);
  std::normal_distribution<double> g01(0.0, 1.0);
  for (auto& n : normals) {
    for (int k = 0; k < 3; ++k) // sequenced draws (see samplePatch)
      n(k) = g01(geometry);
    n.normalize();
  }
  // The map frame: patches around o_true (the sensor), offset so that the centroid is
  // not the origin.
  const Eigen::Vector3d o_true = T_true.topRightCorner<3, 1>();
  InformationWeighting info;
  info.range_sigma = sigma;
  info.correlation_length = 0.0;

  const int runs = 100;
  std::vector<Eigen::Vector3d> errors;
  Eigen::Matrix3d predicted = Eigen::Matrix3d::Zero();
  double mean_l1 = 0.0, sharing = 0.0;
  for (int run = 0; run < runs; ++run) {
    std::mt19937 rng(1000 + run);
    auto tgt = pcl::make_shared<Cloud>();
    Cloud scan_map;
    for (int i = 0; i < 8; ++i) {
      samplePatch(*tgt, o_true + centres[i], normals[i], 1.5, 1000, sigma, rng);
      samplePatch(scan_map, o_true + centres[i], normals[i], 1.5, 300, sigma, rng);
    }
    auto src = transformed(scan_map, T_true.inverse());
    // Start a little off the truth.
    std::normal_distribution<double> off(0.0, 1.0);
    double d[6];
    for (double& x : d) // sequenced draws (see samplePatch)
      x = off(rng);
    const Eigen::Matrix4d guess
        = makeTransformD(0.002 * d[0],
                         0.002 * d[1],
                         0.002 * d[2],
                         {0.02 * d[3], 0.02 * d[4], 0.02 * d[5]})
          * T_true;
    // The target Gaussians of the true planes (l1 = sigma^2, the target point's
    // noise): what is checked is the Hessian's inverse, not the PCA's normals.
    auto exact = pcl::make_shared<PointGaussians>();
    for (std::size_t j = 0; j < tgt->size(); ++j)
      exact->push_back(gaussianFromNormal(
          normals[j / 1000].normalized().cast<float>(), sigma * sigma, 1.0));
    const Registered r
        = registerPair(src, tgt, guess, Weighting::Information, {}, info, 0.3, exact);
    errors.push_back(r.T.topRightCorner<3, 1>() - o_true);
    predicted += r.position_covariance / runs;

    // What the model leaves out, measured: the PCA's l1 against sigma^2, and how
    // many scan points share a target point (sum n_j^2 / sum n_j, 1 when none do).
    double l1 = 0.0;
    for (const auto& g : *r.gaussians)
      l1 += g.eigenvalues(0) / r.gaussians->size();
    mean_l1 += l1 / runs;
    pcl::KdTreeFLANN<P> tree;
    tree.setInputCloud(tgt);
    std::vector<int> hits(tgt->size(), 0);
    pcl::Indices nn(1);
    std::vector<float> d2(1);
    const auto moved = transformed(*src, r.T); // kept alive: a range-for over
    for (const auto& p : *moved)               // *temporary would dangle
      if (tree.nearestKSearch(p, 1, nn, d2) == 1 && d2[0] < 0.09f)
        ++hits[nn[0]];
    double n1 = 0.0, n2 = 0.0;
    for (int h : hits) {
      n1 += h;
      n2 += double(h) * h;
    }
    sharing += n2 / n1 / runs;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& e : errors)
    mean += e / runs;
  Eigen::Matrix3d empirical = Eigen::Matrix3d::Zero();
  for (const auto& e : errors)
    empirical += (e - mean) * (e - mean).transpose() / (runs - 1);
  const double ratio = empirical.trace() / predicted.trace();
  // The residual variance the model assumes (l1 + sigma_r^2) against the one the
  // simulation has (sigma^2 for the scan point, sharing * sigma^2 for the target's).
  const double explained
      = (sigma * sigma + sharing * sigma * sigma) / (mean_l1 + sigma * sigma);
  std::cout << "[ monte-carlo ] " << runs << " runs: empirical / predicted trace "
            << ratio << ", per axis";
  for (int i = 0; i < 3; ++i)
    std::cout << " " << empirical(i, i) / predicted(i, i);
  std::cout << "; predicted sigma (mm) " << 1000 * std::sqrt(predicted(0, 0)) << " "
            << 1000 * std::sqrt(predicted(1, 1)) << " "
            << 1000 * std::sqrt(predicted(2, 2)) << ", mean error (mm) "
            << 1000 * mean.transpose() << "; l1 / sigma^2 " << mean_l1 / (sigma * sigma)
            << ", sharing " << sharing << ", expected ratio " << explained << "\n";
  EXPECT_GT(ratio, 0.5);
  EXPECT_LT(ratio, 2.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(empirical(i, i), 0.5 * predicted(i, i)) << "axis " << i;
    EXPECT_LT(empirical(i, i), 2.0 * predicted(i, i)) << "axis " << i;
  }
  // The excess over 1 is what the two effects predict, within three standard errors
  // of the empirical trace (Gaussian errors: var(tr S) = 2 tr(Sigma^2) / (n - 1): ~10%
  // for 100 runs; another scene of the same kind gave 1.56 where this one gives 1.32).
  const double relative_se
      = std::sqrt(2.0 * (empirical * empirical).trace() / (runs - 1))
        / empirical.trace();
  std::cout << "[ monte-carlo ] ratio / expected " << ratio / explained
            << ", tolerance (3 standard errors) " << 3.0 * relative_se << "\n";
  EXPECT_NEAR(ratio / explained, 1.0, 3.0 * relative_se);
}

// Deflation: duplicating every correspondence leaves N_eff and so the Hessian (M
// doubles, N_eff / M halves); without deflation the Hessian doubles with M.
TEST(Weighting, DeflationCountsCellsNotCorrespondences)
{
  auto tgt = ppi_test::makeScene<P>(0.01, 5, 0.25);
  Cloud src;
  pcl::transformPointCloud(
      *tgt, src, ppi_test::makeTransform(0.01, -0.01, 0.02, {0.05, -0.04, 0.03}));
  auto g = pcl::make_shared<PointGaussians>();
  computePointGaussians<P>(tgt, GaussianEstimationParams(), *g);
  const auto once = identityCorrespondences(src.size());
  pcl::Correspondences twice;
  for (const auto& c : once) {
    twice.push_back(c);
    twice.push_back(c);
  }
  ASSERT_GT(twice.size(), 3u * 4096); // several blocks: cells spanning blocks
  const double L = 1.5;
  // N_eff by brute force.
  std::set<std::tuple<long, long, long>> cells;
  for (std::size_t i = 0; i < tgt->size(); ++i) {
    const P& p = (*tgt)[i];
    if ((*g)[i].valid)
      cells.emplace(std::lround(std::floor(p.x / L)),
                    std::lround(std::floor(p.y / L)),
                    std::lround(std::floor(p.z / L)));
  }

  for (CostMode mode : {CostMode::PointToPlane,
                        CostMode::PointToGaussian,
                        CostMode::GaussianToGaussian}) {
    TransformationEstimationPointToGaussian<P, P> est;
    est.setCostMode(mode);
    est.setTargetGaussians(g);
    est.setWeighting(Weighting::Information);
    const auto hessian = [&](const pcl::Correspondences& c, double cell) {
      InformationWeighting w;
      w.correlation_length = cell;
      est.setInformationWeighting(w);
      return est.evaluate(src, *tgt, c);
    };
    const EstimateDiagnostics a = hessian(once, L), b = hessian(twice, L);
    EXPECT_EQ(a.correspondences, src.size());
    EXPECT_EQ(b.correspondences, 2 * src.size());
    EXPECT_EQ(a.effective_correspondences, cells.size());
    EXPECT_EQ(b.effective_correspondences, cells.size());
    const double scale = a.hessian.cwiseAbs().maxCoeff();
    EXPECT_LT((b.hessian - a.hessian).cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_NEAR(b.cost, a.cost, 1e-12 * a.cost);
    EXPECT_NEAR(b.objective, a.objective, 1e-12 * a.objective);

    const EstimateDiagnostics c = hessian(once, 0.0), d = hessian(twice, -1.0);
    EXPECT_EQ(c.effective_correspondences, c.correspondences);
    EXPECT_EQ(d.effective_correspondences, d.correspondences);
    EXPECT_LT((d.hessian - 2.0 * c.hessian).cwiseAbs().maxCoeff(),
              1e-12 * c.hessian.cwiseAbs().maxCoeff());
    // The deflation factor: H(L) = (N_eff / M) H(no deflation).
    const double f = static_cast<double>(cells.size()) / src.size();
    EXPECT_LT((a.hessian - f * c.hessian).cwiseAbs().maxCoeff(), 1e-12 * scale);

    // The same for any thread count, bit for bit.
    Parallelism par;
    par.threads = 2;
    par.min_pairs_for_threads_accumulation = 1;
    est.setParallelism(par);
    const EstimateDiagnostics b2 = hessian(twice, L);
    EXPECT_EQ(b2.effective_correspondences, b.effective_correspondences);
    for (int i = 0; i < 36; ++i)
      EXPECT_EQ(b2.hessian(i), b.hessian(i)) << i;
  }
}

// Under Information every term keeps its own information: a point-to-plane row weighs
// 1 / (l1 + range_sigma^2), penalties are summed (no 1/K), and the Hessian is that of
// the computed cost.
TEST(Weighting, InformationTermsCarryTheirOwnVariances)
{
  // One correspondence on a plane Gaussian (l1 = 1e-4) and two penalties.
  Cloud src, tgt;
  src.push_back(P(0.f, 0.f, 0.01f));
  tgt.push_back(P(0.f, 0.f, 0.f));
  auto g = pcl::make_shared<PointGaussians>(
      1, gaussianFromNormal(Eigen::Vector3f::UnitZ(), 1e-4, 1.0));
  const Eigen::Matrix3d W1 = Eigen::Vector3d(1e-4, 4e-4, 9e-4).asDiagonal();
  const Eigen::Matrix3d W2 = 4e-4 * Eigen::Matrix3d::Identity();
  TransformationEstimationPointToGaussian<P, P, double> est;
  est.setTargetGaussians(g);
  est.setPenalties(pcl::make_shared<Penalties>(Penalties{
      Penalty({0, 0, 0.02}, {0, 0, 0}, W1), Penalty({1, 0, 0}, {1, 0, 0}, W2)}));
  est.setWeighting(Weighting::Information);
  InformationWeighting w;
  w.range_sigma = 0.03;
  est.setInformationWeighting(w);
  const pcl::Correspondences corr = identityCorrespondences(1);
  const EstimateDiagnostics& d = est.evaluate(src, tgt, corr);
  const double var = (*g)[0].eigenvalues(0) + 0.03 * 0.03; // l1 = 1e-4 (float)
  // Translation block: the point's z row plus both penalties' full information.
  Eigen::Matrix3d expected = W1.inverse() + W2.inverse();
  expected(2, 2) += 1.0 / var;
  EXPECT_LT((d.hessian.bottomRightCorner<3, 3>() - expected).cwiseAbs().maxCoeff(),
            1e-9 * expected.maxCoeff());
  const double dz = src[0].z; // the float 0.01
  EXPECT_NEAR(d.point_cost, dz * dz / var, 1e-12);
  EXPECT_NEAR(d.penalty_cost, 0.02 * 0.02 / 9e-4, 1e-9);
  EXPECT_NEAR(d.objective, d.point_cost + d.penalty_cost, 1e-9);
  EXPECT_NEAR(d.cost, d.point_cost + d.penalty_cost, 1e-9);

  // The Gauss-Newton Hessian is half the numerical Hessian of computeCost, in each
  // mode, with deflation on.
  auto scene = ppi_test::makeScene<P>(0.01, 5, 0.5);
  Cloud moved;
  pcl::transformPointCloud(
      *scene, moved, ppi_test::makeTransform(0.01, -0.01, 0.02, {0.05, -0.04, 0.03}));
  auto gs = pcl::make_shared<PointGaussians>();
  computePointGaussians<P>(scene, GaussianEstimationParams(), *gs);
  const auto all = identityCorrespondences(moved.size());
  for (CostMode mode : {CostMode::PointToPlane,
                        CostMode::PointToGaussian,
                        CostMode::GaussianToGaussian}) {
    TransformationEstimationPointToGaussian<P, P> e;
    e.setCostMode(mode);
    e.setTargetGaussians(gs);
    e.setWeighting(Weighting::Information);
    e.setPenalties(pcl::make_shared<Penalties>(
        Penalties{Penalty({1, 2, 3}, {1.1, 2.05, 2.9}, W1)}));
    const EstimateDiagnostics dd = e.evaluate(moved, *scene, all);
    EXPECT_LT(dd.effective_correspondences, dd.correspondences);
    const Eigen::Vector3d c = dd.centre;
    auto J = [&](const Vector6d& x) {
      return e.computeCost(
          moved, *scene, all, NormalEquations::incrementToTransform(x, c));
    };
    EXPECT_NEAR(J(Vector6d::Zero()), dd.cost, 1e-9 * dd.cost);
    const double h = 1e-5;
    Matrix6d H;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        Vector6d ei = Vector6d::Zero(), ej = Vector6d::Zero();
        ei(i) = h;
        ej(j) = h;
        H(i, j) = (J(ei + ej) - J(ei - ej) - J(-ei + ej) + J(-ei - ej)) / (4 * h * h);
      }
    EXPECT_LT((0.5 * H - dd.hessian).cwiseAbs().maxCoeff(),
              2e-2 * dd.hessian.cwiseAbs().maxCoeff())
        << "mode " << int(mode);
  }
}

// poseCovariance inverts well-posed information and gives free directions a huge,
// finite variance; pointCovariance is J C J^T with J the numerical derivative of the
// increment's action on the point.
TEST(Weighting, PoseAndPointCovariance)
{
  std::mt19937 rng(3);
  std::normal_distribution<double> g01(0.0, 1.0);
  Eigen::Matrix<double, 6, 8> A;
  for (int i = 0; i < A.size(); ++i)
    A(i) = g01(rng);
  const Matrix6d H = 1e4 * A * A.transpose();
  const Matrix6d C = poseCovariance(H);
  EXPECT_LT((C * H - Matrix6d::Identity()).cwiseAbs().maxCoeff(), 1e-8);

  // A free translation (x) and a free rotation (about z).
  Matrix6d Hd = H;
  for (int k : {2, 3}) {
    Hd.row(k).setZero();
    Hd.col(k).setZero();
  }
  const Matrix6d Cd = poseCovariance(Hd);
  ASSERT_TRUE(Cd.allFinite());
  EXPECT_NEAR(Cd(3, 3), kUnconstrainedVariance, 1e-6 * kUnconstrainedVariance);
  EXPECT_GT(Cd(2, 2), 1e3);
  // The constrained block is the inverse of its information.
  const std::array<int, 4> keep = {0, 1, 4, 5};
  Eigen::Matrix4d Hk, Ck;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      Hk(i, j) = Hd(keep[i], keep[j]);
      Ck(i, j) = Cd(keep[i], keep[j]);
    }
  EXPECT_LT((Ck * Hk - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(poseCovariance(Matrix6d::Zero()),
            kUnconstrainedVariance * Matrix6d::Identity());
  Matrix6d Hnan = H;
  Hnan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(poseCovariance(Hnan).allFinite());

  // pointCovariance against the numerical Jacobian of o' = T(x) o about c.
  const Eigen::Vector3d c(2, -1, 0.5), o(-3, 4, 1.5);
  Eigen::Matrix<double, 3, 6> Jn;
  for (int i = 0; i < 6; ++i) {
    Vector6d x = Vector6d::Zero();
    x(i) = 1e-6;
    const Eigen::Vector3d plus
        = (NormalEquations::incrementToTransform(x, c) * o.homogeneous()).head<3>();
    const Eigen::Vector3d minus
        = (NormalEquations::incrementToTransform(-x, c) * o.homogeneous()).head<3>();
    Jn.col(i) = (plus - minus) / 2e-6;
  }
  const Eigen::Matrix3d expected = Jn * C * Jn.transpose();
  EXPECT_LT((pointCovariance(C, c, o) - expected).cwiseAbs().maxCoeff(),
            1e-6 * expected.cwiseAbs().maxCoeff());
  // At the centre only the translation counts.
  EXPECT_LT(
      (pointCovariance(C, c, c) - C.bottomRightCorner<3, 3>()).cwiseAbs().maxCoeff(),
      1e-15);
}

// InformationWeighting::registration_sigma: errors every correspondence shares bound
// the whole registration's precision. With a 1 cm floor the box room's best
// translation sigma is 1 cm (not the ~1 mm of its independent returns), a 2 cm fix
// 2 cm off still moves it less than 1 cm, and the corridor's free axis stays free.
TEST(Weighting, RegistrationFloorBoundsTheTranslationInformation)
{
  const Eigen::Matrix4d T_true = makeTransformD(0.01, -0.02, 0.3, {0.5, -0.3, 1.5});
  auto tgt = boxRoom(0.01, 1);
  auto src = transformed(*boxRoom(0.01, 2), T_true.inverse());
  InformationWeighting floor;
  floor.registration_sigma = 0.01;
  const Registered free = registerPair(src, tgt, T_true, Weighting::Information, {});
  const Registered capped
      = registerPair(src, tgt, T_true, Weighting::Information, {}, floor);
  const auto smallest = [](const Eigen::Matrix3d& C) {
    return std::sqrt(
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvalues().minCoeff());
  };
  std::cout << "[ floor ] best translation sigma " << smallest(free.position_covariance)
            << " m without, " << smallest(capped.position_covariance)
            << " m with a 1 cm floor\n";
  EXPECT_LT(smallest(free.position_covariance), 0.005);
  // The origin's sigma also carries the rotation's lever: at least the floor.
  EXPECT_GT(smallest(capped.position_covariance), 0.0099);
  EXPECT_LT(smallest(capped.position_covariance), 0.02);

  // The fix 2 cm off along the best constrained direction: the floor lets it in by
  // about 1 / (1 + (2 cm / 1 cm)^2) = 1/5 of the offset.
  const Eigen::Vector3d best
      = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(capped.position_covariance)
            .eigenvectors()
            .col(0);
  const Eigen::Vector3d lever(0.2, 0, 0.5);
  const Eigen::Vector3d antenna = (T_true * lever.homogeneous()).head<3>();
  const Penalties pen{makeGnssPenalty(
      antenna + 0.02 * best, 0.02 * 0.02 * Eigen::Matrix3d::Identity(), lever)};
  const Registered pulled
      = registerPair(src, tgt, T_true, Weighting::Information, pen, floor);
  const double moved
      = (pulled.T.topRightCorner<3, 1>() - capped.T.topRightCorner<3, 1>()).norm();
  std::cout << "[ floor ] a 2 cm fix 2 cm off moves the pose " << moved * 1000
            << " mm\n";
  EXPECT_LT(moved, 0.006);
  EXPECT_GT(moved, 0.002);

  auto corridor_tgt = corridorAlongX(20, 0.01, 1);
  auto corridor_src = corridorAlongX(8, 0.01, 2);
  const Penalties along{makeGnssPenalty(Eigen::Vector3d(0.5, 0, 1),
                                        0.02 * 0.02 * Eigen::Matrix3d::Identity(),
                                        Eigen::Vector3d(0, 0, 1))};
  const Registered corridor = registerPair(corridor_src,
                                           corridor_tgt,
                                           makeTransformD(0, 0, 0, {0.1, 0, 0}),
                                           Weighting::Information,
                                           along,
                                           floor);
  EXPECT_GT(corridor.T(0, 3), 0.45);
  EXPECT_NEAR(corridor.T(1, 3), 0.0, 0.01);
}
