// smoothDrift (S1-S2): the map offset b over a run given every scan's measurements, on
// a random walk observed with white noise and filtered by PoseFilter's model.
#include <pcl_penalty_icp/mapper/drift_smoother.h>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mp = pcl_penalty_icp::mapper;

namespace {

struct Walk
{
  std::vector<Eigen::Vector3d> truth;
  std::vector<mp::DriftEstimate> filtered;
};

/// b walks by q per step (per axis), observed each step with noise r; a Kalman filter
/// on b alone (the marginal the mapper records) gives the filtered estimates.
Walk
walk(double q, double r, std::size_t n, std::uint32_t seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto noise
      = [&](double s) { return Eigen::Vector3d(s * g(rng), s * g(rng), s * g(rng)); };
  Walk w;
  Eigen::Vector3d b = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (std::size_t k = 0; k < n; ++k) {
    b += noise(q);
    mp::DriftEstimate e;
    e.predicted_covariance = P + q * q * I;
    const Eigen::Matrix3d K
        = e.predicted_covariance * (e.predicted_covariance + r * r * I).inverse();
    x += K * (b + noise(r) - x);
    P = (I - K) * e.predicted_covariance;
    e.offset = x;
    e.covariance = P;
    w.truth.push_back(b);
    w.filtered.push_back(e);
  }
  return w;
}

double
rms(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b)
{
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    s += (a[i] - b[i]).squaredNorm();
  return std::sqrt(s / a.size());
}

} // namespace

TEST(DriftSmoother, SmoothedOffsetsAreCloserToTheWalkThanTheFilteredOnes)
{
  // A slow walk (1 cm per scan) under 10 cm fixes: the smoother averages the fixes on
  // both sides of each scan.
  const Walk w = walk(0.01, 0.1, 400, 7);
  std::vector<Eigen::Vector3d> f;
  for (const auto& e : w.filtered)
    f.push_back(e.offset);
  const auto s = mp::smoothDrift(w.filtered);
  ASSERT_EQ(s.size(), f.size());
  EXPECT_LT(rms(s, w.truth), 0.8 * rms(f, w.truth));
  EXPECT_EQ(s.back(), f.back()); // nothing after the last scan
}

TEST(DriftSmoother, SmoothedOffsetsChangeLessFromScanToScan)
{
  // The outputs carry the offsets: a smooth offset keeps consecutive scans together.
  const Walk w = walk(0.01, 0.1, 400, 11);
  const auto s = mp::smoothDrift(w.filtered);
  double step_f = 0.0, step_s = 0.0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    step_f += (w.filtered[k].offset - w.filtered[k - 1].offset).norm();
    step_s += (s[k] - s[k - 1]).norm();
  }
  EXPECT_LT(step_s, 0.7 * step_f);
}

TEST(DriftSmoother, ExactOffsetsAndEmptyRunsPassThrough)
{
  EXPECT_TRUE(mp::smoothDrift({}).empty());
  // b exact (zero covariances, before any fix): nothing to smooth.
  std::vector<mp::DriftEstimate> exact(3);
  exact[0].offset = Eigen::Vector3d(1, 2, 3);
  exact[1].offset = Eigen::Vector3d(4, 5, 6);
  exact[2].offset = Eigen::Vector3d(7, 8, 9);
  const auto s = mp::smoothDrift(exact);
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_EQ(s[k], exact[k].offset);
  // A non-finite covariance is not propagated either.
  exact[1].covariance(0, 0) = std::nan("");
  exact[2].predicted_covariance = Eigen::Matrix3d::Identity();
  EXPECT_EQ(mp::smoothDrift(exact)[1], exact[1].offset);
}
