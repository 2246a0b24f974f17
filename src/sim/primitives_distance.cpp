#include <pcl_penalty_icp/sim/primitives.h>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace sim {

namespace {

double
pointSegmentDistance(const Eigen::Vector3d& p,
                     const Eigen::Vector3d& a,
                     const Eigen::Vector3d& b)
{
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  double s = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

} // namespace

double
distance(const Eigen::Vector3d& p, const VerticalCylinder& c)
{
  const double dr = (p.head<2>() - c.center).norm() - c.radius;
  double dz = 0.0;
  if (p.z() < c.z0)
    dz = c.z0 - p.z();
  else if (p.z() > c.z1)
    dz = p.z() - c.z1;
  return std::sqrt(dr * dr + dz * dz);
}

double
distance(const Eigen::Vector3d& p, const Capsule& c)
{
  return std::abs(pointSegmentDistance(p, c.a, c.b) - c.radius);
}

double
distance(const Eigen::Vector3d& p, const OrientedBox& b)
{
  const double cy = std::cos(b.yaw), sy = std::sin(b.yaw);
  const Eigen::Vector3d rel = p - b.center;
  const Eigen::Vector3d l(
      cy * rel.x() + sy * rel.y(), -sy * rel.x() + cy * rel.y(), rel.z());
  const Eigen::Vector3d q = l.cwiseAbs() - b.half_extent;
  if (q.maxCoeff() <= 0.0)
    return -q.maxCoeff();
  return q.cwiseMax(0.0).norm();
}

double
distanceToTriangle(const Eigen::Vector3d& p,
                   const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b,
                   const Eigen::Vector3d& c)
{
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double n2 = n.squaredNorm();
  if (n2 > 0.0) {
    // Barycentric coordinates of the projection of p onto the plane.
    const Eigen::Vector3d ap = p - a;
    const double wb = (ap.cross(c - a)).dot(n) / n2;
    const double wc = ((b - a).cross(ap)).dot(n) / n2;
    if (wb >= 0.0 && wc >= 0.0 && wb + wc <= 1.0)
      return std::abs(ap.dot(n)) / std::sqrt(n2);
  }
  return std::min({pointSegmentDistance(p, a, b),
                   pointSegmentDistance(p, b, c),
                   pointSegmentDistance(p, c, a)});
}

} // namespace sim
} // namespace pcl_penalty_icp
