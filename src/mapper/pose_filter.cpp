#include <pcl_penalty_icp/mapper/pose_filter.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

using H39 = Eigen::Matrix<double, 3, 9>;

H39
gnssRows(bool has_offset)
{
  H39 H = H39::Zero();
  H.block<3, 3>(0, 0).setIdentity();
  if (has_offset)
    H.block<3, 3>(0, 6).setIdentity();
  return H;
}

H39
registrationRows()
{
  H39 H = H39::Zero();
  H.block<3, 3>(0, 0).setIdentity();
  return H;
}

} // namespace

PoseFilter::PoseFilter(const PoseFilterNoise& noise)
: noise_(noise)
, has_offset_state_(noise.map_drift_sigma > 0.0)
{}

void
PoseFilter::initialise(const Eigen::Vector3d& p, const Eigen::Matrix3d& P_first)
{
  x_.setZero();
  x_.segment<3>(0) = p;
  P_.setZero();
  if (has_offset_state_)
    P_.block<3, 3>(6, 6) = P_first;
  else
    P_.block<3, 3>(0, 0) = P_first;
  const double sv = noise_.initial_velocity_sigma;
  P_.block<3, 3>(3, 3) = sv * sv * Eigen::Matrix3d::Identity();
  P_bound_ = P_;
  initialised_ = true;
  predicted_since_start_ = false;
  velocity_measured_ = false;
}

void
PoseFilter::predict(double dt, const Eigen::Matrix3d& R_turn, double heading_sigma)
{
  if (!initialised_ || !(dt > 0.0) || !std::isfinite(dt))
    return;
  if (R_turn.allFinite() && !R_turn.isIdentity(0.0)) {
    // F1': v <- R_turn v, its covariance rows and columns with it.
    Matrix9d G = Matrix9d::Identity();
    G.block<3, 3>(3, 3) = R_turn;
    x_ = G * x_;
    P_ = G * P_ * G.transpose();
    P_bound_ = G * P_bound_ * G.transpose();
  }
  // F1: p += v dt.
  predicted_since_start_ = true;
  const Eigen::Vector3d travel = x_.segment<3>(3) * dt;
  x_.segment<3>(0) += travel;
  Matrix9d F = Matrix9d::Identity();
  F.block<3, 3>(0, 3) = dt * Eigen::Matrix3d::Identity();
  const double d = travel.norm();
  const double h = std::isfinite(heading_sigma) ? heading_sigma * d : 0.0;
  // F2: white acceleration on (p, v); a random walk of b with the distance. P_bound_
  // takes the same steps with the acceleration's bound.
  const auto propagate = [&](Matrix9d& P, double accel_sigma) {
    P = F * P * F.transpose();
    const double q = accel_sigma * accel_sigma;
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    P.block<3, 3>(0, 0) += q * dt * dt * dt * dt / 4.0 * I;
    P.block<3, 3>(0, 3) += q * dt * dt * dt / 2.0 * I;
    P.block<3, 3>(3, 0) += q * dt * dt * dt / 2.0 * I;
    P.block<3, 3>(3, 3) += q * dt * dt * I;
    if (has_offset_state_)
      P.block<3, 3>(6, 6)
          += (noise_.map_drift_sigma * noise_.map_drift_sigma * d + h * h) * I;
  };
  propagate(P_, noise_.accel_sigma);
  propagate(P_bound_, std::max(noise_.accel_sigma, noise_.accel_sigma_bound));
}

Innovation
PoseFilter::innovation(const H39& H,
                       const Eigen::Vector3d& z,
                       const Eigen::Matrix3d& R,
                       const Matrix9d& P) const
{
  Innovation out;
  out.nu = z - H * x_;
  out.S = H * P * H.transpose() + R;
  const Eigen::LLT<Eigen::Matrix3d> llt(out.S);
  if (!out.nu.allFinite() || llt.info() != Eigen::Success)
    out.mahalanobis_squared = std::numeric_limits<double>::infinity();
  else
    out.mahalanobis_squared = out.nu.dot(llt.solve(out.nu));
  return out;
}

bool
PoseFilter::update(const H39& H, const Eigen::Vector3d& z, const Eigen::Matrix3d& R)
{
  const Innovation in = innovation(H, z, R, P_);
  if (!std::isfinite(in.mahalanobis_squared))
    return false;
  // F5, Joseph form (stays symmetric positive semi-definite); P_bound_ with its own
  // gain (its state would be x_ had the filter predicted with the bound).
  const auto gain = [&](const Matrix9d& P, const Eigen::Matrix3d& S) {
    const Eigen::Matrix<double, 9, 3> PHt = P * H.transpose();
    return Eigen::Matrix<double, 9, 3>(
        Eigen::LLT<Eigen::Matrix3d>(S).solve(PHt.transpose()).transpose());
  };
  const auto joseph = [&](Matrix9d& P, const Eigen::Matrix<double, 9, 3>& K) {
    const Matrix9d IKH = Matrix9d::Identity() - K * H;
    P = IKH * P * IKH.transpose() + K * R * K.transpose();
    P = 0.5 * (P + P.transpose()).eval();
  };
  const Eigen::Matrix<double, 9, 3> K = gain(P_, in.S);
  x_ += K * in.nu;
  velocity_measured_ = velocity_measured_ || predicted_since_start_;
  const Eigen::Matrix3d S_bound = H * P_bound_ * H.transpose() + R;
  const Eigen::LLT<Eigen::Matrix3d> llt_bound(S_bound);
  if (llt_bound.info() == Eigen::Success)
    joseph(P_bound_, gain(P_bound_, S_bound));
  joseph(P_, K);
  return true;
}

Innovation
PoseFilter::gnssInnovation(const Eigen::Vector3d& antenna,
                           const Eigen::Matrix3d& R,
                           const Eigen::Vector3d& lever_map) const
{
  return innovation(gnssRows(has_offset_state_), antenna - lever_map, R, P_);
}

Innovation
PoseFilter::registrationInnovation(const Eigen::Vector3d& p,
                                   const Eigen::Matrix3d& R) const
{
  return innovation(registrationRows(), p, R, P_);
}

Innovation
PoseFilter::registrationGateInnovation(const Eigen::Vector3d& p,
                                       const Eigen::Matrix3d& R) const
{
  return innovation(registrationRows(), p, R, P_bound_);
}

bool
PoseFilter::updateGnss(const Eigen::Vector3d& antenna,
                       const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& lever_map)
{
  return initialised_ && update(gnssRows(has_offset_state_), antenna - lever_map, R);
}

bool
PoseFilter::updateRegistration(const Eigen::Vector3d& p, const Eigen::Matrix3d& R)
{
  return initialised_ && update(registrationRows(), p, R);
}

void
PoseFilter::acceptJump(const Eigen::Vector3d& nu)
{
  const int block = has_offset_state_ ? 6 : 0;
  const Eigen::Matrix3d jump = nu * nu.transpose() + 1e-6 * Eigen::Matrix3d::Identity();
  P_.block<3, 3>(block, block) += jump;
  P_bound_.block<3, 3>(block, block) += jump;
}

void
PoseFilter::shiftMapFrame(const Eigen::Vector3d& delta)
{
  if (has_offset_state_)
    x_.segment<3>(6) -= delta;
}

void
PoseFilter::forgetVelocity()
{
  x_.segment<3>(3).setZero();
  const double sv = noise_.initial_velocity_sigma;
  for (Matrix9d* P : {&P_, &P_bound_}) {
    P->block<3, 6>(3, 0).setZero();
    P->block<6, 3>(0, 3).setZero();
    P->block<3, 3>(6, 3).setZero();
    P->block<3, 3>(3, 6).setZero();
    P->block<3, 3>(3, 3) = sv * sv * Eigen::Matrix3d::Identity();
  }
  predicted_since_start_ = false;
  velocity_measured_ = false;
}

void
PoseFilter::setPosition(const Eigen::Vector3d& p)
{
  x_.segment<3>(0) = p;
}

} // namespace mapper
} // namespace pcl_penalty_icp
