#include <pcl_penalty_icp/sim/primitives.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_penalty_icp {
namespace sim {

double
intersect(const Ray& ray,
          const VerticalCylinder& c,
          double t_min,
          double t_max,
          Eigen::Vector3d* normal)
{
  const Eigen::Vector2d o = ray.origin.head<2>() - c.center;
  const Eigen::Vector2d d = ray.direction.head<2>();
  const double a = d.squaredNorm();
  if (a < 1e-18)
    return -1.0;
  const double b = o.dot(d);
  const double cc = o.squaredNorm() - c.radius * c.radius;
  if (cc < 0.0)
    return -1.0; // inside the tube
  const double h = b * b - a * cc;
  if (h < 0.0)
    return -1.0;
  const double t = (-b - std::sqrt(h)) / a;
  if (t <= t_min || t >= t_max)
    return -1.0;
  const double z = ray.origin.z() + t * ray.direction.z();
  if (z < c.z0 || z > c.z1)
    return -1.0;
  if (normal) {
    const Eigen::Vector2d n = (o + t * d) / c.radius;
    *normal = Eigen::Vector3d(n.x(), n.y(), 0.0);
  }
  return t;
}

double
intersect(const Ray& ray,
          const Capsule& c,
          double t_min,
          double t_max,
          Eigen::Vector3d* normal)
{
  // A capsule is convex, so the ray's line meets it in one interval; its entry is the
  // smallest of the entries into the lateral tube (restricted to the segment) and the
  // two end spheres (an entry through a flat end of the tube lies inside a sphere).
  // An entry at or before t_min means the capsule is behind or contains the origin.
  const Eigen::Vector3d ba = c.b - c.a;
  const Eigen::Vector3d oa = ray.origin - c.a;
  const double baba = ba.squaredNorm();
  const double bard = ba.dot(ray.direction);
  const double baoa = ba.dot(oa);
  const double rdoa = ray.direction.dot(oa);
  const double oaoa = oa.squaredNorm();
  const double r2 = c.radius * c.radius;

  const double none = std::numeric_limits<double>::infinity();
  double best = none;
  int which = -1; // 0 tube, 1 sphere a, 2 sphere b
  double best_y = 0.0;
  // Lateral surface: |oa + t d - ((oa + t d).ba / baba) ba|^2 = r^2, times baba.
  const double A = baba - bard * bard;
  if (A > 1e-12 * baba) {
    const double B = baba * rdoa - baoa * bard;
    const double C = baba * oaoa - baoa * baoa - r2 * baba;
    const double h = B * B - A * C;
    if (h < 0.0)
      return -1.0; // the line misses the infinite tube, hence the capsule
    const double t = (-B - std::sqrt(h)) / A;
    const double y = baoa + t * bard; // axial coordinate times |ba|
    if (y > 0.0 && y < baba) {
      best = t;
      which = 0;
      best_y = y;
    }
  }
  // End spheres: oc = o - center, t = -b - sqrt(b^2 - c).
  {
    const double b = rdoa;
    const double h = b * b - (oaoa - r2);
    if (h >= 0.0) {
      const double t = -b - std::sqrt(h);
      if (t < best) {
        best = t;
        which = 1;
      }
    }
  }
  {
    const Eigen::Vector3d ob = ray.origin - c.b;
    const double b = ray.direction.dot(ob);
    const double h = b * b - (ob.squaredNorm() - r2);
    if (h >= 0.0) {
      const double t = -b - std::sqrt(h);
      if (t < best) {
        best = t;
        which = 2;
      }
    }
  }
  if (which < 0 || best <= t_min || best >= t_max)
    return -1.0;
  if (normal) {
    const Eigen::Vector3d p = ray.origin + best * ray.direction;
    const Eigen::Vector3d center = which == 0
                                       ? Eigen::Vector3d(c.a + (best_y / baba) * ba)
                                       : (which == 1 ? c.a : c.b);
    *normal = (p - center) / c.radius;
  }
  return best;
}

double
intersect(const Ray& ray,
          const OrientedBox& b,
          double t_min,
          double t_max,
          Eigen::Vector3d* normal)
{
  const double cy = std::cos(b.yaw), sy = std::sin(b.yaw);
  const Eigen::Vector3d rel = ray.origin - b.center;
  const Eigen::Vector3d o(
      cy * rel.x() + sy * rel.y(), -sy * rel.x() + cy * rel.y(), rel.z());
  const Eigen::Vector3d d(cy * ray.direction.x() + sy * ray.direction.y(),
                          -sy * ray.direction.x() + cy * ray.direction.y(),
                          ray.direction.z());
  double t_near = -1e300, t_far = 1e300;
  int axis = -1;
  double sign = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double h = b.half_extent[i];
    if (std::abs(d[i]) < 1e-15) {
      if (std::abs(o[i]) > h)
        return -1.0;
      continue;
    }
    double t1 = (-h - o[i]) / d[i];
    double t2 = (h - o[i]) / d[i];
    double s = -1.0; // face hit first when entering at t1 is the -h face
    if (t1 > t2) {
      std::swap(t1, t2);
      s = 1.0;
    }
    if (t1 > t_near) {
      t_near = t1;
      axis = i;
      sign = s;
    }
    t_far = std::min(t_far, t2);
  }
  if (axis < 0 || t_near > t_far || t_near <= t_min || t_near >= t_max)
    return -1.0; // miss, or origin inside, or out of range
  if (normal) {
    Eigen::Vector3d nl = Eigen::Vector3d::Zero();
    nl[axis] = sign;
    *normal
        = Eigen::Vector3d(cy * nl.x() - sy * nl.y(), sy * nl.x() + cy * nl.y(), nl.z());
  }
  return t_near;
}

double
intersectTriangle(const Ray& ray,
                  const Eigen::Vector3d& p0,
                  const Eigen::Vector3d& p1,
                  const Eigen::Vector3d& p2,
                  double t_min,
                  double t_max,
                  Eigen::Vector3d* normal)
{
  const Eigen::Vector3d e1 = p1 - p0;
  const Eigen::Vector3d e2 = p2 - p0;
  const Eigen::Vector3d pvec = ray.direction.cross(e2);
  const double det = e1.dot(pvec);
  if (std::abs(det) < 1e-14)
    return -1.0;
  const double inv = 1.0 / det;
  const Eigen::Vector3d tvec = ray.origin - p0;
  const double u = tvec.dot(pvec) * inv;
  if (u < 0.0 || u > 1.0)
    return -1.0;
  const Eigen::Vector3d qvec = tvec.cross(e1);
  const double v = ray.direction.dot(qvec) * inv;
  if (v < 0.0 || u + v > 1.0)
    return -1.0;
  const double t = e2.dot(qvec) * inv;
  if (t <= t_min || t >= t_max)
    return -1.0;
  if (normal)
    *normal = e1.cross(e2).normalized();
  return t;
}

} // namespace sim
} // namespace pcl_penalty_icp
