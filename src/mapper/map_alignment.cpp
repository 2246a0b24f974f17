#include <pcl_penalty_icp/mapper/map_alignment.h>
#include <pcl_penalty_icp/mapper/map_anchor.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

struct Weighted
{
  Eigen::Vector3d a, f;
  Eigen::Matrix3d W; ///< C^-1
};

Eigen::Matrix3d
rz(double yaw)
{
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

/// A2's start: the turn of the weighted 2-D Procrustes problem (scalar weights).
double
procrustesYaw(const std::vector<Weighted>& in,
              const std::vector<double>& w,
              const Eigen::Vector3d& ca,
              const Eigen::Vector3d& cf)
{
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector2d a = (in[i].a - ca).head<2>(), f = (in[i].f - cf).head<2>();
    sxx += w[i] * a.dot(f);
    sxy += w[i] * (a.x() * f.y() - a.y() * f.x());
  }
  return sxx == 0.0 && sxy == 0.0 ? 0.0 : std::atan2(sxy, sxx);
}

} // namespace

MapAlignmentFit
fitMapAlignment(const std::vector<AlignmentPair>& pairs,
                double yaw_sigma,
                double start_yaw)
{
  MapAlignmentFit out;
  std::vector<Weighted> in;
  std::vector<double> w;
  in.reserve(pairs.size());
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cf = Eigen::Vector3d::Zero();
  double sw = 0.0;
  for (const AlignmentPair& p : pairs) {
    Eigen::Matrix3d W;
    if (!p.antenna.allFinite() || !p.fix.allFinite() || !informationOf(p.covariance, W))
      continue;
    in.push_back({p.antenna, p.fix, W});
    w.push_back(1.0 / p.covariance.trace());
    ca += w.back() * p.antenna;
    cf += w.back() * p.fix;
    sw += w.back();
  }
  out.pairs = in.size();
  if (in.empty())
    return out;
  ca /= sw;
  cf /= sw;

  // A1 about the centroid c = ca: r_i = Rz(yaw) (a_i - c) + c + t - f_i. Antennas
  // all within a millimetre of one vertical line (one place) observe no turn.
  double spread = 0.0;
  for (const Weighted& p : in)
    spread = std::max(spread, (p.a - ca).head<2>().norm());
  const bool turn = yaw_sigma > 0.0 && spread > 1e-3;
  const double prior_info
      = turn && std::isfinite(yaw_sigma) ? 1.0 / (yaw_sigma * yaw_sigma) : 0.0;
  double yaw = !turn                      ? 0.0
               : std::isfinite(start_yaw) ? start_yaw
                                          : procrustesYaw(in, w, ca, cf);
  Eigen::Vector3d t = cf - ca;
  Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
  for (int iteration = 0; iteration < 20; ++iteration) {
    H.setZero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    const Eigen::Matrix3d R = rz(yaw);
    for (const Weighted& p : in) {
      const Eigen::Vector3d q = R * (p.a - ca);
      const Eigen::Vector3d r = q + ca + t - p.f;
      Eigen::Matrix<double, 3, 4> J;
      J.col(0) << -q.y(), q.x(), 0.0; // d(Rz(yaw) x) / d yaw = z x (Rz(yaw) x)
      J.rightCols<3>().setIdentity();
      H += J.transpose() * p.W * J;
      g += J.transpose() * p.W * r;
    }
    H(0, 0) += prior_info;
    g(0) += prior_info * yaw;
    Eigen::Vector4d dx = Eigen::Vector4d::Zero();
    if (turn)
      dx = H.ldlt().solve(-g);
    else // translation only: one linear step
      dx.tail<3>() = H.bottomRightCorner<3, 3>().ldlt().solve(-g.tail<3>());
    if (!dx.allFinite())
      break;
    yaw += dx(0);
    t += dx.tail<3>();
    if (std::abs(dx(0)) < 1e-10 && dx.tail<3>().norm() < 1e-7)
      break;
  }
  if (!std::isfinite(yaw) || !t.allFinite())
    return out;
  out.yaw = std::remainder(yaw, 2.0 * M_PI);
  if (turn) {
    const Eigen::Matrix4d Hinv = H.ldlt().solve(Eigen::Matrix4d::Identity());
    out.yaw_sigma = Hinv(0, 0) > 0.0 ? std::sqrt(Hinv(0, 0)) : 0.0;
  }
  // A1 as p_enu = Rz (p - c) + c + t.
  const Eigen::Matrix3d R = rz(out.yaw);
  out.T_enu_map.linear() = R;
  out.T_enu_map.translation() = ca + t - R * ca;
  return out;
}

} // namespace mapper
} // namespace pcl_penalty_icp
