// The prior's filter (PoseFilter, equations F1-F5) and its gate (MahalanobisGate):
// consistency of the estimates and innovations (NEES, NIS) on simulated motion whose
// noise is the filter's model, its second covariance (P_bound) that the registration
// gate uses, and the gate's decisions on outliers and real jumps.
#include <pcl_penalty_icp/mapper/mahalanobis_gate.h>
#include <pcl_penalty_icp/mapper/mode_table.h>
#include <pcl_penalty_icp/mapper/pose_filter.h>

#include <gtest/gtest.h>

#include <random>

namespace mp = pcl_penalty_icp::mapper;

namespace {

struct Consistency
{
  double nees = 0.0; ///< mean of e^T P^-1 e over the states compared
  double nis = 0.0;  ///< mean of nu^T S^-1 nu over the fixes
};

/// A platform under white acceleration (constant over each step: the discrete white
/// noise acceleration model of F2), fixes of the antenna with white noise, and in
/// `with_registrations` a map offset b walking with the distance (F2) and
/// registrations of p. Returns the mean NEES of (p, v) (and b) and the mean NIS of
/// the fixes after a burn-in.
Consistency
simulate(bool with_registrations, std::uint32_t seed)
{
  mp::PoseFilterNoise noise;
  noise.accel_sigma = 1.5;
  noise.map_drift_sigma = with_registrations ? 0.05 : 0.0;
  const double dt = 0.1, sigma_fix = 0.3, sigma_reg = 0.02;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto gauss3 = [&](double s) {
    return Eigen::Vector3d(s * n01(rng), s * n01(rng), s * n01(rng));
  };
  const Eigen::Vector3d lever(0.2, 0.0, 1.0);
  const Eigen::Matrix3d R_fix = sigma_fix * sigma_fix * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d R_reg = sigma_reg * sigma_reg * Eigen::Matrix3d::Identity();

  Eigen::Vector3d p(0, 0, 0), v(3.0, 0.5, 0.0), b(0, 0, 0);
  mp::PoseFilter f(noise);
  // Start at the truth's statistics: p from one fix, v within its initial sigma.
  f.initialise(p + gauss3(sigma_fix), R_fix);
  v = gauss3(noise.initial_velocity_sigma);
  Consistency c;
  int n_nees = 0, n_nis = 0;
  const int steps = 1500, burn_in = 100;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector3d a = gauss3(noise.accel_sigma);
    const Eigen::Vector3d travel = v * dt + 0.5 * a * dt * dt;
    // The filter walks b with its own estimate of the travel, |v_hat| dt; the truth
    // with the true one: close once v is known.
    p += travel;
    v += a * dt;
    f.predict(dt);
    if (with_registrations)
      b += gauss3(noise.map_drift_sigma * std::sqrt(f.velocity().norm() * dt));
    const Eigen::Vector3d fix = p + b + lever + gauss3(sigma_fix);
    const mp::Innovation in = f.gnssInnovation(fix, R_fix, lever);
    EXPECT_TRUE(f.updateGnss(fix, R_fix, lever));
    if (with_registrations) {
      EXPECT_TRUE(f.updateRegistration(p + gauss3(sigma_reg), R_reg));
    }
    if (k < burn_in)
      continue;
    c.nis += in.mahalanobis_squared;
    ++n_nis;
    const int n = with_registrations ? 9 : 6;
    Eigen::VectorXd e(n);
    e.head<3>() = f.position() - p;
    e.segment<3>(3) = f.velocity() - v;
    if (with_registrations)
      e.tail<3>() = f.mapOffset() - b;
    const Eigen::MatrixXd P = f.covariance().topLeftCorner(n, n);
    c.nees += e.dot(P.ldlt().solve(e)) / n;
    ++n_nees;
  }
  c.nees /= n_nees;
  c.nis /= n_nis * 3.0;
  return c;
}

} // namespace

TEST(PoseFilter, EstimatesAndInnovationsAreConsistentOnSimulatedMotion)
{
  // NEES and NIS per degree of freedom average 1 when the covariance is the error's.
  // 1400 steps x 4 seeds of (correlated) samples: within 15%.
  for (bool reg : {false, true}) {
    double nees = 0.0, nis = 0.0;
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
      const Consistency c = simulate(reg, seed);
      nees += c.nees / 4.0;
      nis += c.nis / 4.0;
    }
    SCOPED_TRACE(reg ? "fixes + registrations + map offset" : "fixes only");
    EXPECT_NEAR(nees, 1.0, 0.15);
    EXPECT_NEAR(nis, 1.0, 0.15);
  }
}

TEST(PoseFilter, RegistrationsPinPositionFixesPinTheOffset)
{
  mp::PoseFilter f;
  f.initialise(Eigen::Vector3d::Zero(), 0.01 * Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d R_fix = 0.02 * 0.02 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d R_reg = 0.005 * 0.005 * Eigen::Matrix3d::Identity();
  // Driving east at 5 m/s; the registrations follow the map, the (precise) fixes say
  // 1 m north of it: the map is offset from the GNSS frame (b walks with the travel),
  // and the position stays where the map says.
  for (int k = 1; k <= 100; ++k) {
    f.predict(0.1);
    const Eigen::Vector3d p(0.5 * k, 0.0, 0.0);
    f.updateGnss(p + Eigen::Vector3d(0, 1, 0), R_fix, Eigen::Vector3d::Zero());
    f.updateRegistration(p, R_reg);
  }
  EXPECT_NEAR(f.position().y(), 0.0, 0.02);
  EXPECT_NEAR(f.mapOffset().y(), 1.0, 0.02);
  EXPECT_NEAR(f.velocity().x(), 5.0, 0.05);
}

TEST(PoseFilter, VelocityIsKnownAfterASecondPosition)
{
  // The first pose says nothing of the velocity; nor does a prediction, however long;
  // a second position does. A jump forgets it again.
  mp::PoseFilter f;
  EXPECT_FALSE(f.velocityKnown()); // not initialised
  f.initialise(Eigen::Vector3d::Zero(), 1e-4 * Eigen::Matrix3d::Identity());
  EXPECT_FALSE(f.velocityKnown());
  f.predict(0.5);
  EXPECT_FALSE(f.velocityKnown());
  // A fix reads p + b: with b as uncertain as the first fix, it still pins p - p0.
  f.updateGnss(Eigen::Vector3d(4.5, 0, 0),
               4e-4 * Eigen::Matrix3d::Identity(),
               Eigen::Vector3d::Zero());
  EXPECT_TRUE(f.velocityKnown());
  EXPECT_NEAR(f.velocity().x(), 9.0, 0.5);
  f.forgetVelocity();
  EXPECT_FALSE(f.velocityKnown());
  f.predict(0.5);
  f.updateRegistration(Eigen::Vector3d(9.0, 0, 0),
                       2.5e-3 * Eigen::Matrix3d::Identity());
  EXPECT_TRUE(f.velocityKnown());
  // Whatever the initial velocity sigma (a start known to be at rest: 1 mm/s).
  mp::PoseFilterNoise at_rest;
  at_rest.initial_velocity_sigma = 1e-3;
  mp::PoseFilter g(at_rest);
  g.initialise(Eigen::Vector3d::Zero(), 1e-4 * Eigen::Matrix3d::Identity());
  g.updateRegistration(Eigen::Vector3d::Zero(), 2.5e-3 * Eigen::Matrix3d::Identity());
  EXPECT_FALSE(g.velocityKnown()); // the same instant: no velocity in it
  g.predict(0.1);
  g.updateRegistration(Eigen::Vector3d::Zero(), 2.5e-3 * Eigen::Matrix3d::Identity());
  EXPECT_TRUE(g.velocityKnown());
}

TEST(PoseFilter, MapFrameShiftMovesTheOffsetOnly)
{
  mp::PoseFilter f;
  f.initialise(Eigen::Vector3d(1, 2, 3), Eigen::Matrix3d::Identity());
  f.shiftMapFrame(Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(f.position(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(f.mapOffset(), Eigen::Vector3d(-0.5, 0, 0));
}

TEST(PoseFilter, NonPositiveDefiniteMeasurementCovarianceChangesNothing)
{
  mp::PoseFilter f;
  f.initialise(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  f.predict(0.1);
  const auto before = f.covariance();
  Eigen::Matrix3d bad = -10.0 * Eigen::Matrix3d::Identity();
  EXPECT_FALSE(f.updateRegistration(Eigen::Vector3d(1, 0, 0), bad));
  bad.setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(f.updateGnss(Eigen::Vector3d(1, 0, 0), bad, Eigen::Vector3d::Zero()));
  EXPECT_EQ(f.covariance(), before);
  EXPECT_EQ(f.position(), Eigen::Vector3d::Zero());
}

namespace {

mp::Innovation
innovationOf(const Eigen::Vector3d& nu, double sigma)
{
  mp::Innovation in;
  in.nu = nu;
  in.S = sigma * sigma * Eigen::Matrix3d::Identity();
  in.mahalanobis_squared = nu.squaredNorm() / (sigma * sigma);
  return in;
}

} // namespace

TEST(PoseFilter, GateCovarianceIsTheBoundsAndEqualsPWithoutLearning)
{
  mp::PoseFilterNoise noise;
  noise.accel_sigma = 2.0;
  noise.accel_sigma_bound = 2.0;
  mp::PoseFilter f(noise);
  f.initialise(Eigen::Vector3d::Zero(), 0.01 * Eigen::Matrix3d::Identity());
  const Eigen::Matrix3d R = 0.05 * 0.05 * Eigen::Matrix3d::Identity();
  for (int k = 1; k <= 20; ++k) {
    f.predict(1.0);
    f.updateRegistration(Eigen::Vector3d(k, 0, 0), R);
  }
  mp::PoseFilter learnt = f;
  f.predict(1.0);
  const Eigen::Vector3d z(21.0, 0.0, 0.0);
  // The same steps: the gate's covariance is the filter's, bit for bit.
  EXPECT_EQ(f.registrationGateInnovation(z, R).S, f.registrationInnovation(z, R).S);
  // Predicting with a learnt 0.2 m/s^2: the filter's prediction narrows, the gate's
  // stays as wide as 2 m/s^2 allows.
  learnt.setAccelSigma(0.2);
  learnt.predict(1.0);
  const double s_filter = learnt.registrationInnovation(z, R).S(0, 0);
  const double s_gate = learnt.registrationGateInnovation(z, R).S(0, 0);
  EXPECT_LT(s_filter, 0.25 * s_gate);
  EXPECT_NEAR(s_gate, f.registrationInnovation(z, R).S(0, 0), 1e-12);
}

TEST(MahalanobisGate, OneOutlierIsRejectedAndTheStreamGoesOn)
{
  mp::MahalanobisGate gate(5.0, 3);
  EXPECT_EQ(gate.test(innovationOf({0.02, 0, 0}, 0.03)), mp::GateDecision::Accepted);
  EXPECT_EQ(gate.test(innovationOf({10.0, 0, 0}, 0.03)), mp::GateDecision::Rejected);
  EXPECT_EQ(gate.rejectedInRow(), 1u);
  EXPECT_EQ(gate.test(innovationOf({-0.03, 0.01, 0}, 0.03)),
            mp::GateDecision::Accepted);
  EXPECT_EQ(gate.rejectedInRow(), 0u);
}

TEST(MahalanobisGate, RealJumpIsAcceptedAfterTheStatedEvidence)
{
  // The prediction is 4 m off (fixes agree with each other to their noise): rejected
  // twice, accepted on the third.
  mp::MahalanobisGate gate(5.0, 3);
  EXPECT_EQ(gate.test(innovationOf({4.00, 0.01, 0}, 0.05)), mp::GateDecision::Rejected);
  EXPECT_EQ(gate.test(innovationOf({4.03, -0.02, 0}, 0.05)),
            mp::GateDecision::Rejected);
  EXPECT_EQ(gate.test(innovationOf({3.98, 0.0, 0.02}, 0.05)),
            mp::GateDecision::AcceptedOnEvidence);
  EXPECT_EQ(gate.rejectedInRow(), 0u);
}

TEST(MahalanobisGate, ScatteredOutliersNeverMakeEvidence)
{
  mp::MahalanobisGate gate(5.0, 3);
  const Eigen::Vector3d jumps[]
      = {{4, 0, 0}, {0, -5, 0}, {-3, 3, 0}, {6, 1, 0}, {0, 0, 4}, {-4, -4, 0}};
  for (const auto& j : jumps)
    EXPECT_EQ(gate.test(innovationOf(j, 0.05)), mp::GateDecision::Rejected);
  // Non-finite innovations are rejected and are never evidence.
  mp::Innovation nan = innovationOf({1, 0, 0}, 0.05);
  nan.mahalanobis_squared = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 5; ++k)
    EXPECT_EQ(gate.test(nan), mp::GateDecision::Rejected);
}

TEST(MahalanobisGate, RefusesAbsurdSettings)
{
  EXPECT_THROW(mp::MahalanobisGate(0.0, 3), std::invalid_argument);
  EXPECT_THROW(mp::MahalanobisGate(std::nan(""), 3), std::invalid_argument);
  EXPECT_THROW(mp::MahalanobisGate(5.0, 0), std::invalid_argument);
}

TEST(ModeTable, PriorIsTheFilterWithoutRegistrations)
{
  EXPECT_FALSE(mp::modeRow(mp::MapperMode::Prior).registration);
  EXPECT_TRUE(mp::modeRow(mp::MapperMode::Prior).gnss_filter);
  EXPECT_FALSE(mp::modeRow(mp::MapperMode::Baseline).gnss_penalty);
  EXPECT_TRUE(mp::modeRow(mp::MapperMode::PenaltyGnss).gnss_penalty);
  EXPECT_FALSE(mp::modeRow(mp::MapperMode::PenaltyGnss).attitude_penalty);
  EXPECT_TRUE(mp::modeRow(mp::MapperMode::Penalty).attitude_penalty);
  for (const auto& row : mp::kModeTable)
    EXPECT_TRUE(!row.attitude_penalty || row.gnss_penalty);
}
