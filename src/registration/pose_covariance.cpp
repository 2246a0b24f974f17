#include <pcl_penalty_icp/pose_covariance.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {

Matrix6d
poseCovariance(const Matrix6d& information, double relative_threshold)
{
  const Matrix6d H = 0.5 * (information + information.transpose());
  if (!H.allFinite() || !(H.diagonal().maxCoeff() > 0.0))
    return kUnconstrainedVariance * Matrix6d::Identity();
  // Rotation in metres, as NormalEquations::solve: H_s = S H S, S = diag(1/L, 1), so
  // H^-1 = S H_s^-1 S.
  const Vector6d s = rotationInMetresScaling(H);
  const Matrix6d Hs = s.asDiagonal() * H * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(Hs);
  const double lmax = es.eigenvalues().maxCoeff();
  Vector6d variance;
  for (int i = 0; i < 6; ++i) {
    const double l = es.eigenvalues()(i);
    variance(i) = l > relative_threshold * lmax && l > 0.0
                      ? std::min(1.0 / l, kUnconstrainedVariance)
                      : kUnconstrainedVariance;
  }
  const Matrix6d Cs
      = es.eigenvectors() * variance.asDiagonal() * es.eigenvectors().transpose();
  const Matrix6d C = s.asDiagonal() * Cs * s.asDiagonal();
  return 0.5 * (C + C.transpose());
}

Eigen::Matrix3d
pointCovariance(const Matrix6d& pose_covariance,
                const Eigen::Vector3d& centre,
                const Eigen::Vector3d& point)
{
  const Eigen::Vector3d a = point - centre;
  Eigen::Matrix3d A; // [a]_x: A w = a x w
  A << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>() = -A; // omega x a = -a x omega
  J.rightCols<3>().setIdentity();
  const Eigen::Matrix3d C = J * pose_covariance * J.transpose();
  return 0.5 * (C + C.transpose());
}

} // namespace pcl_penalty_icp
