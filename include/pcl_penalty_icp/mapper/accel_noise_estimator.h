/**
 * \file accel_noise_estimator.h
 * \brief The constant-velocity prediction's acceleration noise, learnt from the
 *        registrations' innovations (covariance matching, equation F6).
 */
#pragma once

#include <pcl_penalty_icp/mapper/pose_filter.h>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief sigma_a of PoseFilter's F2, estimated from how far the registrations land
 * from the prediction.
 *
 * The configured `prior.accel_sigma` bounds what a platform can do (a car's braking);
 * what it does between two scans is usually much less (a sled at walking pace), and a
 * prediction wider than its real error lets a fix metres off through the gate and
 * moves the ICP's start out of its basin. The registrations measure the prediction's
 * real error: a registration's innovation nu (against the prediction before the fix)
 * has covariance S = P_pp^- + C, whose part c sigma_a^2 I (c = dt^4 / 4, F2) is the
 * acceleration's. So
 *
 * (F6) sigma_i'^2 = (nu_i^T nu_i - tr S_i) / (3 c_i) + sigma_i^2,
 *
 * sigma_i the value predicted with, is one registration's estimate; its variance, if
 * the model holds, is v_i = 2 (tr S_i / 3 c_i)^2 / 3 (nu^T nu is a chi-square of S).
 * The estimate pools them by inverse variance with weights decaying over
 * kMemorySeconds, and the filter predicts with the pooled value plus one standard
 * error, clamped to [sigma_min, sigma_max]:
 *
 *   w_i = exp(-age_i / kMemorySeconds) / v_i,
 *   sigma_a^2 = sum w_i sigma_i'^2 / sum w_i + sqrt(sum w_i^2 v_i) / sum w_i.
 *
 * A registration is learnt from only when c sigma_max^2 exceeds its own variance
 * (tr R / 3), where the bound's acceleration would show at all. So it learns
 * where the innovations can tell (scans 0.4-1 s apart: 0.3 m/s^2 moves a scan 2.5-15
 * cm from the prediction) and keeps the bound where they cannot and it does not
 * matter (10 Hz: 1.5 mm, under the registrations' noise). Only registrations
 * the gate accepted are learnt from, and the gate judges a registration against the
 * prediction as wide as sigma_max allows (PoseFilter::registrationGateInnovation): a
 * manoeuvre the learnt noise had not seen is still accepted, and learnt from. At
 * sigma_min = sigma_max nothing is learnt. */
class AccelNoiseEstimator
{
public:
  /// s: the weights' e-folding time (a platform's manoeuvring changes over tens of
  /// seconds).
  static constexpr double kMemorySeconds = 10.0;

  AccelNoiseEstimator(double sigma_min, double sigma_max);

  /** \brief The sigma_a to predict with (sigma_max before any registration). */
  double sigma() const;

  /** \brief One registration's innovation `in` (its covariance R) against a
   * prediction over dt seconds made with sigma_a = `sigma_used`. Ignored for dt <= 0
   * or a non-finite input. */
  void
  add(const Innovation& in, const Eigen::Matrix3d& R, double dt, double sigma_used);

private:
  double sigma_min_;
  double sigma_max_;
  double numerator_ = 0.0;   ///< sum w_i sigma_i'^2
  double denominator_ = 0.0; ///< sum w_i
  double spread_ = 0.0;      ///< sum w_i^2 v_i
};

} // namespace mapper
} // namespace pcl_penalty_icp
