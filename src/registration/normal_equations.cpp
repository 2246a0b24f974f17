#include <pcl_penalty_icp/normal_equations.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cmath>

namespace pcl_penalty_icp {

Vector6d
NormalEquations::jacobian(const Eigen::Vector3d& p,
                          const Eigen::Vector3d& n,
                          const Eigen::Vector3d& c)
{
  Vector6d J;
  J.head<3>() = (p - c).cross(n);
  J.tail<3>() = n;
  return J;
}

bool
NormalEquations::accumulate(const Vector6d& J, double r, double w)
{
  if (!(w > 0.0) || !std::isfinite(w) || !J.allFinite() || !std::isfinite(r))
    return false;
  // Full outer product (both triangles; hessian() reads the lower one): a fixed-size
  // product, cheaper than the generic selfadjoint rank update.
  H_.noalias() += (w * J) * J.transpose();
  g_ += (w * r) * J;
  cost_ += w * r * r;
  ++terms_;
  return true;
}

bool
NormalEquations::addTerm(const Eigen::Vector3d& p,
                         const Eigen::Vector3d& q,
                         const Eigen::Vector3d& n,
                         double w)
{
  if (!p.allFinite() || !q.allFinite() || !n.allFinite())
    return false;
  return accumulate(jacobian(p, n, centre_), n.dot(q - p), w);
}

bool
NormalEquations::addInformationTerm(const Eigen::Vector3d& p,
                                    const Eigen::Vector3d& q,
                                    const Eigen::Matrix3d& omega)
{
  if (!p.allFinite() || !q.allFinite() || !omega.allFinite() || !(omega.trace() > 0.0))
    return false;
  const Eigen::Vector3d a = p - centre_;
  Eigen::Matrix3d A; // [a]_x: A n = a x n
  A << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  const Eigen::Vector3d e = q - p;
  const Eigen::Matrix3d AO = A * omega;
  const Eigen::Vector3d oe = omega * e;
  H_.topLeftCorner<3, 3>().noalias() += AO * A.transpose();
  H_.topRightCorner<3, 3>() += AO;
  H_.bottomLeftCorner<3, 3>() += AO.transpose();
  H_.bottomRightCorner<3, 3>() += omega;
  g_.head<3>().noalias() += A * oe;
  g_.tail<3>() += oe;
  cost_ += e.dot(oe);
  ++terms_;
  return true;
}

bool
NormalEquations::addDirectionTerm(const Eigen::Vector3d& d,
                                  const Eigen::Vector3d& d_q,
                                  const Eigen::Vector3d& n,
                                  double w)
{
  if (!d.allFinite() || !d_q.allFinite() || !n.allFinite())
    return false;
  Vector6d J = Vector6d::Zero();
  J.head<3>() = d.cross(n);
  return accumulate(J, n.dot(d_q - d), w);
}

void
NormalEquations::merge(const NormalEquations& other)
{
  H_ += other.H_;
  g_ += other.g_;
  cost_ += other.cost_;
  terms_ += other.terms_;
}

Vector6d
rotationInMetresScaling(const Matrix6d& H)
{
  // omega' = L omega with L^2 = tr(H_rot) / tr(H_trans), the characteristic lever arm
  // of the terms. Unlike a per-variable (Jacobi) scaling this keeps a direction with
  // no information small, so a relative threshold can see it.
  const double tr_rot = H.topLeftCorner<3, 3>().trace();
  const double tr_trans = H.bottomRightCorner<3, 3>().trace();
  double L = 1.0;
  if (tr_rot > 0.0 && tr_trans > 0.0)
    L = std::sqrt(tr_rot / tr_trans);
  Vector6d s;
  s << Eigen::Vector3d::Constant(1.0 / L), Eigen::Vector3d::Ones();
  return s;
}

Vector6d
NormalEquations::solve(double relative_threshold, int* rank) const
{
  const Matrix6d H = H_.selfadjointView<Eigen::Lower>();
  Vector6d x = Vector6d::Zero();
  if (rank)
    *rank = 0;
  if (!(H.diagonal().maxCoeff() > 0.0) || !H.allFinite() || !g_.allFinite())
    return x;
  const Vector6d s = rotationInMetresScaling(H);
  const Matrix6d Hs = s.asDiagonal() * H * s.asDiagonal();
  const Vector6d gs = s.asDiagonal() * g_;
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(Hs);
  const double lmax = es.eigenvalues().maxCoeff();
  Vector6d y = Vector6d::Zero();
  int r = 0;
  for (int i = 0; i < 6; ++i) {
    const double l = es.eigenvalues()(i);
    if (l > relative_threshold * lmax) {
      const Vector6d v = es.eigenvectors().col(i);
      y += v * (v.dot(gs) / l);
      ++r;
    }
  }
  if (rank)
    *rank = r;
  x = s.asDiagonal() * y;
  return x;
}

Eigen::Matrix4d
NormalEquations::incrementToTransform(const Vector6d& x, const Eigen::Vector3d& centre)
{
  const Eigen::Vector3d w = x.head<3>();
  const double angle = w.norm();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (angle > 0.0)
    R = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = centre + x.tail<3>() - R * centre;
  return T;
}

} // namespace pcl_penalty_icp
