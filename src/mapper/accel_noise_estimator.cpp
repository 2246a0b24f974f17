#include <pcl_penalty_icp/mapper/accel_noise_estimator.h>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace mapper {

AccelNoiseEstimator::AccelNoiseEstimator(double sigma_min, double sigma_max)
: sigma_min_(std::min(sigma_min, sigma_max))
, sigma_max_(sigma_max)
{}

double
AccelNoiseEstimator::sigma() const
{
  if (!(denominator_ > 0.0) || !(sigma_min_ < sigma_max_))
    return sigma_max_;
  // F6: the pooled estimate plus one standard error.
  const double var = (numerator_ + std::sqrt(spread_)) / denominator_;
  if (!std::isfinite(var))
    return sigma_max_;
  return std::clamp(std::sqrt(std::max(var, 0.0)), sigma_min_, sigma_max_);
}

void
AccelNoiseEstimator::add(const Innovation& in,
                         const Eigen::Matrix3d& R,
                         double dt,
                         double sigma_used)
{
  if (!(dt > 0.0) || !std::isfinite(dt) || !in.nu.allFinite() || !in.S.allFinite()
      || !R.allFinite() || !std::isfinite(sigma_used))
    return;
  const double c3 = 3.0 * dt * dt * dt * dt / 4.0;
  const double s = in.S.trace() / c3; // tr S / (3 c)
  if (!(s > 0.0) || !std::isfinite(s))
    return;
  // Only where the bound's acceleration would show above the registration's noise: at
  // 10 Hz it would not, and the prediction is then as narrow as the registrations
  // allow anyway.
  if (c3 * sigma_max_ * sigma_max_ < R.trace())
    return;
  // F6: this registration's estimate and its variance; older weights decay.
  const double estimate
      = (in.nu.squaredNorm() - in.S.trace()) / c3 + sigma_used * sigma_used;
  const double v = 2.0 * s * s / 3.0;
  const double keep = std::exp(-dt / kMemorySeconds);
  numerator_ = keep * numerator_ + estimate / v;
  denominator_ = keep * denominator_ + 1.0 / v;
  spread_ = keep * keep * spread_ + 1.0 / v;
}

} // namespace mapper
} // namespace pcl_penalty_icp
