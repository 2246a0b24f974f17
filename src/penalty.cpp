#include <pcl_penalty_icp/penalty.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pcl_penalty_icp {

void
validateCovariance(const Eigen::Matrix3d& cov, const std::string& what)
{
  if (!cov.allFinite())
    throw std::invalid_argument(what + " has non-finite entries");
  const double scale = cov.cwiseAbs().maxCoeff();
  if ((cov - cov.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(scale, 1e-300)) {
    std::ostringstream s;
    s << what << " is not symmetric:\n" << cov;
    throw std::invalid_argument(s.str());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() != Eigen::Success || !(es.eigenvalues()(0) > 0.0)) {
    std::ostringstream s;
    s << what << " is not positive-definite (smallest eigenvalue "
      << es.eigenvalues()(0) << "):\n"
      << cov;
    throw std::invalid_argument(s.str());
  }
}

Penalty::Penalty(const Eigen::Vector3d& point_map,
                 const Eigen::Vector3d& point_scan,
                 const Eigen::Matrix3d& covariance)
: point_map_(point_map)
, point_scan_(point_scan)
, covariance_(covariance)
{
  if (!point_map.allFinite() || !point_scan.allFinite())
    throw std::invalid_argument("penalty point is not finite");
  validateCovariance(covariance, "penalty covariance");
  // Symmetric eigen solver: W = N diag(l) N^T, l ascending (eq. 3 applied to W_k).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(
      0.5 * (covariance + covariance.transpose()));
  eigenvectors_ = es.eigenvectors();
  eigenvalues_ = es.eigenvalues();
}

double
Penalty::mahalanobisSquared(const Eigen::Isometry3d& T_map_scan) const
{
  const Eigen::Vector3d e = point_map_ - T_map_scan * point_scan_;
  const Eigen::Vector3d proj = eigenvectors_.transpose() * e;
  return (proj.array().square() / eigenvalues_.array()).sum();
}

Penalty
makeGnssPenalty(const Eigen::Vector3d& antenna_map,
                const Eigen::Matrix3d& covariance,
                const Eigen::Vector3d& lever_arm_scan)
{
  return Penalty(antenna_map, lever_arm_scan, covariance);
}

Penalties
makeGnssAttitudePenalties(const Eigen::Vector3d& antenna_map,
                          const Eigen::Matrix3d& covariance,
                          const Eigen::Vector3d& lever_arm_scan,
                          const Eigen::Quaterniond& R_map_scan_q,
                          const AttitudePenaltyConfig& config)
{
  if (!(config.gravity_arm > 0.0) || !(config.heading_arm > 0.0)
      || !(config.roll_pitch_stddev >= 0.0) || !(config.heading_stddev >= 0.0))
    throw std::invalid_argument(
        "attitude penalty: arms must be > 0 and standard deviations >= 0");
  if (!R_map_scan_q.coeffs().allFinite() || R_map_scan_q.norm() < 1e-9)
    throw std::invalid_argument("attitude penalty: IMU orientation is not finite");
  const Eigen::Matrix3d R = R_map_scan_q.normalized().toRotationMatrix();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d h = R.col(0);
  h.z() = 0.0;
  if (h.norm() < 0.2) { // scan x axis near vertical: use its y axis
    h = R.col(1);
    h.z() = 0.0;
  }
  h.normalize();
  const Eigen::Vector3d lateral = z.cross(h);

  Penalties out;
  out.reserve(3);
  out.emplace_back(antenna_map, lever_arm_scan, covariance);

  const double sg = config.gravity_arm * config.roll_pitch_stddev;
  Eigen::Matrix3d W2 = covariance;
  W2(0, 0) += sg * sg;
  W2(1, 1) += sg * sg;
  const Eigen::Vector3d below = -config.gravity_arm * z;
  out.emplace_back(antenna_map + below, lever_arm_scan + R.transpose() * below, W2);

  const double sh = config.heading_arm * config.heading_stddev;
  const double sv = config.heading_arm * config.roll_pitch_stddev;
  const Eigen::Matrix3d W3 = covariance + sh * sh * lateral * lateral.transpose()
                             + sv * sv * z * z.transpose();
  const Eigen::Vector3d ahead = config.heading_arm * h;
  out.emplace_back(antenna_map + ahead, lever_arm_scan + R.transpose() * ahead, W3);
  return out;
}

} // namespace pcl_penalty_icp
