#include <pcl_penalty_icp/sim/world.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace sim {

World::World(Terrain terrain,
             std::vector<VerticalCylinder> trunks,
             std::vector<Capsule> capsules,
             std::vector<OrientedBox> boxes,
             std::vector<Tree> trees)
: terrain_(std::move(terrain))
, trunks_(std::move(trunks))
, capsules_(std::move(capsules))
, boxes_(std::move(boxes))
, trees_(std::move(trees))
{
  const int nx = terrain_.nx(), ny = terrain_.ny();
  if (nx <= 0 || ny <= 0)
    throw std::invalid_argument("sim::World: the terrain has no cells");
  if (trunks_.size() >= (1u << kTypeShift) || capsules_.size() >= (1u << kTypeShift))
    throw std::invalid_argument("sim::World: too many primitives");
  const std::size_t num_cells = static_cast<std::size_t>(nx) * ny;
  capsule_bounds_.reserve(capsules_.size());
  for (const Capsule& c : capsules_) {
    const Eigen::Vector3d m = 0.5 * (c.a + c.b);
    capsule_bounds_.emplace_back(
        m.x(), m.y(), m.z(), 0.5 * (c.b - c.a).norm() + c.radius);
  }
  cell_zmax_.assign(num_cells, 0.0f);
  z_min_ = std::numeric_limits<double>::infinity();
  z_max_ = -z_min_;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      cell_zmax_[cellIndex(i, j)] = static_cast<float>(terrain_.cellMax(i, j));
      z_min_ = std::min(z_min_, terrain_.cellMin(i, j));
      z_max_ = std::max(z_max_, terrain_.cellMax(i, j));
    }

  // Two passes over the primitives: count refs per cell, then fill (CSR).
  std::vector<std::uint32_t> count(num_cells + 1, 0);
  auto forCells = [&](const Eigen::Vector4d& bb, auto&& fn) {
    const int i0 = std::max(0, terrain_.cellX(bb[0]));
    const int j0 = std::max(0, terrain_.cellY(bb[1]));
    const int i1 = std::min(nx - 1, terrain_.cellX(bb[2]));
    const int j1 = std::min(ny - 1, terrain_.cellY(bb[3]));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        fn(cellIndex(i, j));
  };
  auto visitAll = [&](auto&& fn) {
    for (std::size_t k = 0; k < trunks_.size(); ++k)
      forCells(xyBounds(trunks_[k]), [&](std::size_t c) {
        fn(c, (kTrunk << kTypeShift) | static_cast<std::uint32_t>(k), topZ(trunks_[k]));
      });
    for (std::size_t k = 0; k < capsules_.size(); ++k)
      forCells(xyBounds(capsules_[k]), [&](std::size_t c) {
        fn(c,
           (kCapsule << kTypeShift) | static_cast<std::uint32_t>(k),
           topZ(capsules_[k]));
      });
    for (std::size_t k = 0; k < boxes_.size(); ++k)
      forCells(xyBounds(boxes_[k]), [&](std::size_t c) {
        fn(c, (kBox << kTypeShift) | static_cast<std::uint32_t>(k), topZ(boxes_[k]));
      });
  };
  visitAll([&](std::size_t c, std::uint32_t, double z) {
    ++count[c + 1];
    cell_zmax_[c] = std::max(cell_zmax_[c], static_cast<float>(z) + 1e-3f);
    z_max_ = std::max(z_max_, z);
  });
  for (std::size_t c = 0; c < num_cells; ++c)
    count[c + 1] += count[c];
  cell_offset_ = count;
  cell_refs_.resize(cell_offset_.back());
  std::vector<std::uint32_t> fill(cell_offset_.begin(), cell_offset_.end() - 1);
  visitAll(
      [&](std::size_t c, std::uint32_t ref, double) { cell_refs_[fill[c]++] = ref; });
}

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

double
World::distanceRef(std::uint32_t ref, const Eigen::Vector3d& p) const
{
  const std::uint32_t type = ref >> kTypeShift;
  const std::uint32_t k = ref & ((1u << kTypeShift) - 1);
  if (type == kTrunk)
    return distance(p, trunks_[k]);
  if (type == kCapsule)
    return distance(p, capsules_[k]);
  return distance(p, boxes_[k]);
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
World::distanceToSurface(const Eigen::Vector3d& p) const
{
  const int nx = terrain_.nx(), ny = terrain_.ny();
  const int ci = std::clamp(terrain_.cellX(p.x()), 0, nx - 1);
  const int cj = std::clamp(terrain_.cellY(p.y()), 0, ny - 1);
  const double c = terrain_.cellSize();
  double best = std::numeric_limits<double>::infinity();
  const int max_ring = std::max(nx, ny);
  auto visit = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nx || j >= ny)
      return;
    best = std::min(best, terrain_.distanceToCell(p, i, j));
    const std::size_t k = cellIndex(i, j);
    for (std::uint32_t r = cell_offset_[k]; r < cell_offset_[k + 1]; ++r)
      best = std::min(best, distanceRef(cell_refs_[r], p));
  };
  for (int ring = 0; ring <= max_ring; ++ring) {
    if (ring == 0)
      visit(ci, cj);
    else
      for (int t = -ring; t <= ring; ++t) {
        visit(ci + t, cj - ring);
        visit(ci + t, cj + ring);
        if (t != -ring && t != ring) {
          visit(ci - ring, cj + t);
          visit(ci + ring, cj + t);
        }
      }
    // Everything not yet visited lies at least ring * c away in x or y.
    if (best <= ring * c)
      break;
  }
  return best;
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
