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

Penalty
Penalty::direction(const Eigen::Vector3d& direction_map,
                   const Eigen::Vector3d& direction_scan,
                   const Eigen::Matrix3d& covariance)
{
  Penalty p(direction_map, direction_scan, covariance);
  p.kind_ = Kind::Direction;
  return p;
}

double
Penalty::mahalanobisSquared(const Eigen::Isometry3d& T_map_scan) const
{
  const Eigen::Vector3d e
      = isDirection() ? Eigen::Vector3d(point_map_ - T_map_scan.linear() * point_scan_)
                      : Eigen::Vector3d(point_map_ - T_map_scan * point_scan_);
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
  const double sh = config.heading_arm * config.heading_stddev;
  const double sv = config.heading_arm * config.roll_pitch_stddev;
  // A floor keeps A positive-definite when a standard deviation is 0.
  const double floor = 1e-12 * (1.0 + config.gravity_arm + config.heading_arm);
  const Eigen::Matrix3d A2 = (sg * sg + floor) * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d A3 = sh * sh * lateral * lateral.transpose()
                             + sv * sv * (z * z.transpose() + h * h.transpose())
                             + floor * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d below = -config.gravity_arm * z;
  const Eigen::Vector3d ahead = config.heading_arm * h;
  if (config.correlated) {
    out.push_back(Penalty::direction(below, R.transpose() * below, A2));
    out.push_back(Penalty::direction(ahead, R.transpose() * ahead, A3));
  } else {
    out.emplace_back(
        antenna_map + below, lever_arm_scan + R.transpose() * below, covariance + A2);
    out.emplace_back(
        antenna_map + ahead, lever_arm_scan + R.transpose() * ahead, covariance + A3);
  }
  return out;
}

} // namespace pcl_penalty_icp
