// GNSS model: reported covariance consistent with the applied errors (NEES ~ 3),
// canopy degradation and the optimistic report.
#include <pcl_penalty_icp/sim/gnss_model.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace pcl_penalty_icp;
using namespace pcl_penalty_icp::sim;

namespace {

// Straight walk at 1 m/s through alternating 200 m open / 200 m dense stretches.
std::vector<GnssSample>
runGnss(const GnssConfig& cfg, double duration, std::uint64_t seed)
{
  GnssModel model(cfg, seed);
  return model.simulate(
      0.0,
      duration,
      [](double t) { return Eigen::Vector3d(t, 0.3 * t, 2.0); },
      [](const Eigen::Vector3d& p) {
        const double phase = std::fmod(p.x(), 400.0);
        return phase < 200.0 ? 0.05 : 0.3 + 0.5 * std::fmod(p.x(), 200.0) / 200.0;
      });
}

double
nees(const GnssSample& s)
{
  const Eigen::Vector3d e = s.fix.position_enu - s.true_position;
  return e.dot(s.fix.covariance.inverse() * e);
}

} // namespace

TEST(SimGnss, ReportedCovarianceIsConsistentWithTheAppliedErrors)
{
  GnssConfig cfg;
  const auto samples = runGnss(cfg, 8000.0, 11);
  double sum = 0.0, sum_fixed = 0.0, sum_deg = 0.0;
  int n = 0, n_fixed = 0, n_deg = 0, outliers = 0, nofix = 0;
  for (const auto& s : samples) {
    if (s.fix.status == io::GnssStatus::NoFix) {
      ++nofix;
      continue;
    }
    if (s.outlier) {
      ++outliers;
      EXPECT_GT((s.fix.position_enu - s.true_position).norm(), 1.0);
      continue;
    }
    const double v = nees(s);
    sum += v;
    ++n;
    if (s.fix.status == io::GnssStatus::Fixed) {
      sum_fixed += v;
      ++n_fixed;
    } else {
      sum_deg += v;
      ++n_deg;
    }
  }
  ASSERT_GT(n, 30000);
  EXPECT_NEAR(sum / n, 3.0, 0.25);
  EXPECT_NEAR(sum_fixed / n_fixed, 3.0, 0.35);
  EXPECT_NEAR(sum_deg / n_deg, 3.0, 0.35);
  EXPECT_GT(outliers, 20);
  EXPECT_GT(nofix, 5);
  // Silent dropouts leave gaps longer than one period.
  int gaps = 0;
  for (std::size_t k = 1; k < samples.size(); ++k)
    gaps += samples[k].fix.stamp - samples[k - 1].fix.stamp > 0.3;
  EXPECT_GT(gaps, 2);
}

TEST(SimGnss, CanopyDegradesTheSolution)
{
  const auto samples = runGnss(GnssConfig(), 2000.0, 3);
  double open_sigma = 0.0, dense_sigma = 0.0;
  int n_open = 0, n_dense = 0, fixed_open = 0, fixed_dense = 0;
  for (const auto& s : samples) {
    if (s.fix.status == io::GnssStatus::NoFix)
      continue;
    const double phase = std::fmod(s.true_position.x(), 400.0);
    // Geometric mean of the ellipse axes (the ellipse has an aspect ratio).
    const double sigma_h
        = std::pow(s.fix.covariance.topLeftCorner<2, 2>().determinant(), 0.25);
    if (phase > 20.0 && phase < 200.0) { // open, after re-fixing
      open_sigma += sigma_h;
      ++n_open;
      fixed_open += s.fix.status == io::GnssStatus::Fixed;
    } else if (phase > 250.0) {
      dense_sigma += sigma_h;
      ++n_dense;
      fixed_dense += s.fix.status == io::GnssStatus::Fixed;
    }
  }
  EXPECT_GT(fixed_open, 0.95 * n_open);
  EXPECT_EQ(fixed_dense, 0);
  EXPECT_NEAR(open_sigma / n_open, 0.02, 1e-9);
  EXPECT_GT(dense_sigma / n_dense, 0.5);
}

TEST(SimGnss, OptimisticReportUnderstatesTheErrors)
{
  GnssConfig cfg;
  cfg.optimistic = true;
  const auto samples = runGnss(cfg, 2000.0, 5);
  double sum = 0.0;
  int n = 0;
  for (const auto& s : samples)
    if (s.fix.status != io::GnssStatus::NoFix && !s.outlier) {
      sum += nees(s);
      ++n;
      EXPECT_TRUE(s.applied_covariance.isApprox(s.fix.covariance * 6.25));
    }
  EXPECT_GT(sum / n, 12.0);
}
