/**
 * \file gnss_model.h
 * \brief RTK rover model: Fixed / Float / Single solutions driven by the sky occlusion
 *        at the antenna, time-correlated errors whose marginal covariance is exactly
 *        the applied one, multipath outliers and short dropouts.
 *
 * The applied error is e_k = L_k z_k with L_k L_k^T = Sigma_k (the applied covariance)
 * and z_k a unit Gauss-Markov process (z_k = a z_{k-1} + sqrt(1 - a^2) w_k), so each
 * e_k ~ N(0, Sigma_k) and the NEES e^T Sigma^-1 e averages 3 (outliers excluded). The
 * reported covariance equals Sigma_k, or Sigma_k / optimistic_factor^2 when
 * `optimistic` (as real receivers report).
 *
 * With a GnssGrade set (GnssConfig::grade) the receiver is of one fixed grade whatever
 * the sky, as for the streams generated from a recorded trajectory
 * (trajectory_streams.h): every epoch has the grade's status, sigmas and correlation
 * time, a circular horizontal error, and outliers and dropouts at their
 * full-occlusion rates (both off unless asked for).
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace pcl_penalty_icp {
namespace sim {

/** \brief A receiver of one fixed grade: status, applied sigmas (per horizontal axis
 * and vertical) and the correlation time of its first-order Gauss-Markov error. */
struct GnssGrade
{
  io::GnssStatus status = io::GnssStatus::Fixed;
  double sigma_h_m = 0.02; ///< per horizontal axis (east, north)
  double sigma_v_m = 0.04; ///< up
  double tau_s = 30.0;     ///< correlation time of the error
};

/// Smallest sigma a GnssGrade receiver reports (m): none reports a zero covariance,
/// even when the applied error is zero (a zero-error grade).
constexpr double kMinReportedSigma = 1e-3;

struct GnssConfig
{
  double rate_hz = 5.0;
  double fixed_sigma_h_m = 0.02;
  double fixed_sigma_v_m = 0.04;
  double float_sigma_h_min_m = 0.3;
  double float_sigma_h_max_m = 1.0;
  double single_sigma_h_min_m = 1.0;
  double single_sigma_h_max_m = 3.0;
  double vertical_factor = 1.8;     ///< vertical / horizontal sigma when degraded
  double occlusion_fixed = 0.2;     ///< smoothed sky occlusion below which RTK fixes
  double occlusion_float = 0.5;     ///< ... below which the solution is float
  double occlusion_max = 0.85;      ///< single-solution sigma is largest from here
  double smoothing_s = 2.0;         ///< time constant of the occlusion seen
  double refix_time_s = 8.0;        ///< clear sky needed to regain a fix
  double correlation_fixed_s = 1.0; ///< error correlation time when fixed
  double correlation_degraded_s = 5.0;
  double outlier_probability = 0.03; ///< per degraded fix, at full occlusion
  double outlier_min_m = 2.0;
  double outlier_max_m = 8.0;
  double dropout_rate_hz = 0.02; ///< dropout episodes per second at full occlusion
  double dropout_min_s = 1.0;
  double dropout_max_s = 4.0;
  bool optimistic = false;        ///< report a covariance smaller than the applied one
  double optimistic_factor = 2.5; ///< reported sigma = applied sigma / factor
  /// Unset: status and sigmas follow the sky occlusion (the simulator). Set: a
  /// receiver of this grade whatever the sky (sigmas may be 0: no error).
  std::optional<GnssGrade> grade;

  void validate() const;
};

/** \brief One epoch with its truth (for tests and evaluation). */
struct GnssSample
{
  io::GnssFix fix;
  Eigen::Vector3d true_position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d applied_covariance = Eigen::Matrix3d::Identity();
  double occlusion = 0.0; ///< smoothed sky occlusion at the antenna
  bool outlier = false;   ///< a multipath jump not covered by the covariance
};

class GnssModel
{
public:
  GnssModel(const GnssConfig& config, std::uint64_t seed);

  /** \brief Epochs from t0 to t1 at rate_hz; `antenna_at(t)` is the true antenna
   * position (ENU), `occlusion_at(p)` the sky occlusion (0..1) at p (not called, and
   * may be empty, with a grade). Dropout episodes give either no records or NoFix
   * records. */
  std::vector<GnssSample>
  simulate(double t0,
           double t1,
           const std::function<Eigen::Vector3d(double)>& antenna_at,
           const std::function<double(const Eigen::Vector3d&)>& occlusion_at) const;

  /** \brief The fixes alone (what the dataset stores). */
  static std::vector<io::GnssFix> fixes(const std::vector<GnssSample>& samples);

  const GnssConfig&
  config() const
  {
    return config_;
  }

private:
  GnssConfig config_;
  std::uint64_t seed_;
};

} // namespace sim
} // namespace pcl_penalty_icp
