#include <pcl_penalty_icp/io/trajectory_plane.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace io {

namespace {

/// Spread below which the positions count as one point or one line (m).
constexpr double kDegenerateSpread = 1e-3;
/// A plane is fitted only when the positions spread across their line at least this
/// many times more than off the plane.
constexpr double kLineRatio = 10.0;

} // namespace

TrajectoryPlane
fitTrajectoryPlane(const std::vector<StampedPose>& trajectory)
{
  TrajectoryPlane out;
  std::vector<Eigen::Vector3d> p;
  p.reserve(trajectory.size());
  for (const StampedPose& s : trajectory)
    if (s.pose.translation().allFinite())
      p.push_back(s.pose.translation());
  if (p.empty()) {
    out.degenerate = true;
    return out;
  }
  for (const Eigen::Vector3d& x : p)
    out.centroid += x / static_cast<double>(p.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& x : p)
    scatter += (x - out.centroid) * (x - out.centroid).transpose();
  scatter /= static_cast<double>(p.size());
  // Eigenvalues ascending: the normal is the direction of least spread, the line
  // (when the positions are collinear) the one of most.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d spread = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  if (spread(2) < kDegenerateSpread) {
    out.degenerate = true; // one point: no direction at all
    out.normal = z;
  } else if (spread(1) < kDegenerateSpread || spread(1) < kLineRatio * spread(0)) {
    // One line, or so nearly one that the plane's turn about it is the positions'
    // noise: the plane through the line closest to horizontal.
    out.degenerate = true;
    const Eigen::Vector3d d = eig.eigenvectors().col(2);
    const Eigen::Vector3d n = z - z.dot(d) * d;
    out.normal
        = n.norm() > 1e-9 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitX();
  } else {
    out.normal = eig.eigenvectors().col(0);
  }
  if (out.normal.z() < 0.0)
    out.normal = -out.normal;
  double sum2 = 0.0;
  for (const Eigen::Vector3d& x : p) {
    const double d = std::abs((x - out.centroid).dot(out.normal));
    sum2 += d * d;
    out.max_m = std::max(out.max_m, d);
  }
  out.rms_m = std::sqrt(sum2 / static_cast<double>(p.size()));
  return out;
}

} // namespace io
} // namespace pcl_penalty_icp
