#include <pcl_penalty_icp/sim/world.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace pcl_penalty_icp {
namespace sim {

double
World::intersectRef(std::uint32_t ref,
                    const Ray& ray,
                    double t_min,
                    double t_max,
                    Eigen::Vector3d* n,
                    Material* m) const
{
  const std::uint32_t type = ref >> kTypeShift;
  const std::uint32_t k = ref & ((1u << kTypeShift) - 1);
  if (type == kTrunk) {
    *m = Material::Bark;
    return intersect(ray, trunks_[k], t_min, t_max, n);
  }
  if (type == kCapsule) {
    *m = Material::Foliage;
    return intersect(ray, capsules_[k], t_min, t_max, n);
  }
  *m = Material::Wall;
  return intersect(ray, boxes_[k], t_min, t_max, n);
}

RayHit
World::castRay(const Ray& ray, double t_max, double t_min) const
{
  RayHit out;
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  const double c = terrain_.cellSize();
  const double gx0 = terrain_.x0(), gy0 = terrain_.y0();
  const double gx1 = gx0 + c * terrain_.nx(), gy1 = gy0 + c * terrain_.ny();

  // Clip [t_min, t_max] to the grid's xy extent and the world's z slab.
  double t0 = t_min, t1 = t_max;
  auto clip = [&](double oo, double dd, double lo, double hi) {
    if (std::abs(dd) < 1e-300)
      return oo >= lo && oo <= hi;
    double a = (lo - oo) / dd, b = (hi - oo) / dd;
    if (a > b)
      std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  if (!clip(o.x(), d.x(), gx0, gx1) || !clip(o.y(), d.y(), gy0, gy1)
      || !clip(o.z(), d.z(), z_min_ - 1e-3, z_max_ + 1e-3))
    return out;

  // 2D DDA (Amanatides & Woo) over the terrain cells.
  const Eigen::Vector3d p0 = o + t0 * d;
  int i = std::clamp(terrain_.cellX(p0.x()), 0, terrain_.nx() - 1);
  int j = std::clamp(terrain_.cellY(p0.y()), 0, terrain_.ny() - 1);
  const int step_i = d.x() > 0.0 ? 1 : -1;
  const int step_j = d.y() > 0.0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double dt_i = std::abs(d.x()) > 1e-300 ? c / std::abs(d.x()) : inf;
  const double dt_j = std::abs(d.y()) > 1e-300 ? c / std::abs(d.y()) : inf;
  double next_i = std::abs(d.x()) > 1e-300
                      ? (gx0 + (i + (step_i > 0 ? 1 : 0)) * c - o.x()) / d.x()
                      : inf;
  double next_j = std::abs(d.y()) > 1e-300
                      ? (gy0 + (j + (step_j > 0 ? 1 : 0)) * c - o.y()) / d.y()
                      : inf;

  double best = t1;
  bool found = false;
  Eigen::Vector3d n, best_n = Eigen::Vector3d::UnitZ();
  Material m, best_m = Material::Snow;
  double t_enter = t0;
  std::uint32_t mailbox[64];
  std::fill(std::begin(mailbox), std::end(mailbox), 0xFFFFFFFFu);
  while (true) {
    const double t_exit = std::min({next_i, next_j, t1});
    const std::size_t ci = cellIndex(i, j);
    const double z_lo
        = std::min(o.z() + t_enter * d.z(), o.z() + std::min(t_exit, best) * d.z());
    if (z_lo <= cell_zmax_[ci]) {
      const double t = terrain_.intersectCell(ray, i, j, t_min, best, &n);
      if (t > 0.0) {
        best = t;
        best_n = n;
        best_m = Material::Snow;
        found = true;
      }
      for (std::uint32_t r = cell_offset_[ci]; r < cell_offset_[ci + 1]; ++r) {
        const std::uint32_t ref = cell_refs_[r];
        // Each primitive needs testing once per ray (best only shrinks).
        std::uint32_t& slot = mailbox[ref & 63u];
        if (slot == ref)
          continue;
        slot = ref;
        if ((ref >> kTypeShift) == kCapsule) {
          // Bounding-sphere rejection before the exact capsule test.
          const Eigen::Vector4d& bs = capsule_bounds_[ref & ((1u << kTypeShift) - 1)];
          const Eigen::Vector3d v = bs.head<3>() - o;
          const double tc = v.dot(d);
          if (tc + bs.w() < t_min || tc - bs.w() > best
              || v.squaredNorm() - tc * tc > bs.w() * bs.w())
            continue;
        }
        const double tr = intersectRef(ref, ray, t_min, best, &n, &m);
        if (tr > 0.0) {
          best = tr;
          best_n = n;
          best_m = m;
          found = true;
        }
      }
    } else if (d.z() >= 0.0 && o.z() + t_enter * d.z() > z_max_) {
      break; // above everything and rising
    }
    if (best <= t_exit || t_exit >= t1)
      break;
    t_enter = t_exit;
    if (next_i < next_j) {
      i += step_i;
      next_i += dt_i;
      if (i < 0 || i >= terrain_.nx())
        break;
    } else {
      j += step_j;
      next_j += dt_j;
      if (j < 0 || j >= terrain_.ny())
        break;
    }
  }
  if (found) {
    out.hit = true;
    out.range = best;
    out.point = o + best * d;
    out.normal = best_n;
    out.material = best_m;
  }
  return out;
}

RayHit
World::castRayBruteForce(const Ray& ray, double t_max, double t_min) const
{
  RayHit out;
  double best = t_max;
  Eigen::Vector3d n;
  Material m;
  auto take = [&](double t, Material mat) {
    if (t > 0.0 && t < best) {
      best = t;
      out.hit = true;
      out.normal = n;
      out.material = mat;
    }
  };
  for (int j = 0; j < terrain_.ny(); ++j)
    for (int i = 0; i < terrain_.nx(); ++i)
      take(terrain_.intersectCell(ray, i, j, t_min, best, &n), Material::Snow);
  auto testRef = [&](std::uint32_t ref) {
    const double t = intersectRef(ref, ray, t_min, best, &n, &m);
    take(t, m);
  };
  for (std::uint32_t k = 0; k < trunks_.size(); ++k)
    testRef((kTrunk << kTypeShift) | k);
  for (std::uint32_t k = 0; k < capsules_.size(); ++k)
    testRef((kCapsule << kTypeShift) | k);
  for (std::uint32_t k = 0; k < boxes_.size(); ++k)
    testRef((kBox << kTypeShift) | k);
  if (out.hit) {
    out.range = best;
    out.point = ray.origin + best * ray.direction;
  }
  return out;
}

double
World::skyOcclusion(const Eigen::Vector3d& p) const
{
  int blocked = 0, total = 0;
  auto cast = [&](double elev_deg, double az_deg) {
    const double e = elev_deg * M_PI / 180.0, a = az_deg * M_PI / 180.0;
    Ray r;
    r.origin = p;
    r.direction = Eigen::Vector3d(
        std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    ++total;
    if (castRay(r, 80.0, 0.05).hit)
      ++blocked;
  };
  cast(90.0, 0.0);
  for (int k = 0; k < 8; ++k) {
    cast(65.0, 45.0 * k);
    cast(42.0, 45.0 * k + 22.5);
    cast(20.0, 45.0 * k);
  }
  return static_cast<double>(blocked) / total;
}

} // namespace sim
} // namespace pcl_penalty_icp
