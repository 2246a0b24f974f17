#include <pcl_penalty_icp/sim/primitives.h>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace sim {

Eigen::Vector4d
xyBounds(const VerticalCylinder& c)
{
  return {c.center.x() - c.radius,
          c.center.y() - c.radius,
          c.center.x() + c.radius,
          c.center.y() + c.radius};
}

Eigen::Vector4d
xyBounds(const Capsule& c)
{
  return {std::min(c.a.x(), c.b.x()) - c.radius,
          std::min(c.a.y(), c.b.y()) - c.radius,
          std::max(c.a.x(), c.b.x()) + c.radius,
          std::max(c.a.y(), c.b.y()) + c.radius};
}

Eigen::Vector4d
xyBounds(const OrientedBox& b)
{
  const double cy = std::abs(std::cos(b.yaw)), sy = std::abs(std::sin(b.yaw));
  const double ex = cy * b.half_extent.x() + sy * b.half_extent.y();
  const double ey = sy * b.half_extent.x() + cy * b.half_extent.y();
  return {b.center.x() - ex, b.center.y() - ey, b.center.x() + ex, b.center.y() + ey};
}

double
topZ(const VerticalCylinder& c)
{
  return c.z1;
}

double
topZ(const Capsule& c)
{
  return std::max(c.a.z(), c.b.z()) + c.radius;
}

double
topZ(const OrientedBox& b)
{
  return b.center.z() + b.half_extent.z();
}

} // namespace sim
} // namespace pcl_penalty_icp
