#include <pcl_penalty_icp/mapper/target_point.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace mapper {

void
TargetPoint::setGaussian(const PointGaussian& g, bool final)
{
  point_and_final_ = point() | (final ? kFinalBit : 0u);
  if (!g.valid || !g.eigenvalues.allFinite() || !(g.eigenvalues.minCoeff() > 0.f)) {
    std::fill(eigenvalues_, eigenvalues_ + 3, 0.f);
    std::fill(quaternion_, quaternion_ + 4, std::int16_t(0));
    return;
  }
  Eigen::Matrix3f R = g.eigenvectors;
  if (R.determinant() < 0.f)
    R.col(2) = -R.col(2); // a Gaussian does not depend on the eigenvectors' signs
  Eigen::Quaternionf q(R);
  q.normalize();
  if (q.w() < 0.f)
    q.coeffs() = -q.coeffs();
  for (int i = 0; i < 4; ++i)
    quaternion_[i] = static_cast<std::int16_t>(std::lround(q.coeffs()[i] * 32767.f));
  for (int i = 0; i < 3; ++i)
    eigenvalues_[i] = g.eigenvalues[i];
}

PointGaussian
TargetPoint::gaussian() const
{
  PointGaussian g;
  if (!valid())
    return g;
  Eigen::Quaternionf q(quaternion_[3], quaternion_[0], quaternion_[1], quaternion_[2]);
  q.normalize();
  g.eigenvectors = q.toRotationMatrix();
  g.eigenvalues = Eigen::Vector3f(eigenvalues_[0], eigenvalues_[1], eigenvalues_[2]);
  g.valid = true;
  return g;
}

Eigen::Vector3f
TargetPoint::sidedNormal() const
{
  // First column of the rotation matrix of q = (x, y, z, w).
  Eigen::Quaternionf q(quaternion_[3], quaternion_[0], quaternion_[1], quaternion_[2]);
  q.normalize();
  Eigen::Vector3f n(1.f - 2.f * (q.y() * q.y() + q.z() * q.z()),
                    2.f * (q.x() * q.y() + q.z() * q.w()),
                    2.f * (q.x() * q.z() - q.y() * q.w()));
  return n;
}

Eigen::Vector3f
TargetPoint::normal() const
{
  const Eigen::Vector3f n = sidedNormal();
  return n.z() < 0.f ? Eigen::Vector3f(-n) : n;
}

void
orientAsBefore(PointGaussian& g,
               const TargetPoint& tp,
               const Eigen::Vector3f& p,
               const Eigen::Vector3f& viewpoint)
{
  if (tp.valid())
    orientLike(g, tp.sidedNormal());
  else
    orientTowards(g, p, viewpoint);
}

} // namespace mapper
} // namespace pcl_penalty_icp
