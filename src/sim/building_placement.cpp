#include "world_generator_steps.h"

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace sim {
namespace detail {

namespace {

/// Moves the box outwards from `rs`, a metre at a time (at most 40 tries), until no
/// route sample within 30 m comes closer to it than its leg's clearing plus a metre.
void
pushClearOfRoute(OrientedBox& box,
                 const Route& route,
                 const RouteSample& rs,
                 double side,
                 double offset,
                 double clearing)
{
  const auto& samples = route.samples();
  const Eigen::Vector2d across(-std::sin(rs.heading), std::cos(rs.heading));
  for (int attempt = 0; attempt < 40; ++attempt, offset += 1.0) {
    box.center.head<2>() = rs.xy + side * offset * across;
    bool clear = true;
    for (std::size_t k = 0; k < samples.size() && clear; k += 2) {
      const Eigen::Vector3d q(samples[k].xy.x(), samples[k].xy.y(), box.center.z());
      const double d = (samples[k].xy - box.center.head<2>()).norm();
      if (d < 30.0 && distance(q, box) < clearing + 1.0)
        clear = false;
    }
    if (clear)
      break;
  }
}

/// Gives the box its vertical extent: the base 0.3 m below the lowest snow under the
/// footprint (no gap shows on a slope), the roof `height` above the highest.
void
sinkIntoSnow(OrientedBox& box, double height, const Terrain& terrain)
{
  double zlo = 1e300, zhi = -1e300;
  const double cy = std::cos(box.yaw), sy = std::sin(box.yaw);
  for (double u = -1.0; u <= 1.0; u += 0.25)
    for (double v = -1.0; v <= 1.0; v += 0.25) {
      const double lx = u * box.half_extent.x(), ly = v * box.half_extent.y();
      const double z = terrain.height(box.center.x() + cy * lx - sy * ly,
                                      box.center.y() + sy * lx + cy * ly);
      zlo = std::min(zlo, z);
      zhi = std::max(zhi, z);
    }
  const double base = zlo - 0.3, top = zhi + height;
  box.center.z() = 0.5 * (base + top);
  box.half_extent.z() = 0.5 * (top - base);
}

/// Building `b`: even ones near the start of the loop, odd ones near its end; pairs
/// alternate between the left and the right side.
OrientedBox
placeBuilding(int b, const Route& route, const Terrain& terrain, Rng& rng)
{
  const double along = rng.uniform(6.0, 22.0);
  const double s = (b % 2 == 0) ? along : route.length() - along;
  const RouteSample rs = route.at(s);
  const double side = (b / 2) % 2 == 0 ? 1.0 : -1.0;
  OrientedBox box;
  box.yaw = rs.heading + rng.uniform(-0.25, 0.25);
  // Flat (zero height) while it is pushed clear: the clearance test is in the plane.
  // Width drawn before length, in sequence (argument order is unspecified).
  const double half_width = rng.uniform(2.5, 4.5);
  const double half_length = rng.uniform(3.0, 6.0);
  box.half_extent = Eigen::Vector3d(half_length, half_width, 0.0);
  const double clearing = route.legs()[rs.leg].clearing_half_width_m;
  const double offset = clearing + rng.uniform(3.0, 8.0) + box.half_extent.y();
  const double height = rng.uniform(3.0, 6.0);
  pushClearOfRoute(box, route, rs, side, offset, clearing);
  sinkIntoSnow(box, height, terrain);
  return box;
}

} // namespace

std::vector<OrientedBox>
placeBuildings(int count, const Route& route, const Terrain& terrain, Rng& rng)
{
  std::vector<OrientedBox> boxes;
  for (int b = 0; b < count; ++b)
    boxes.push_back(placeBuilding(b, route, terrain, rng));
  return boxes;
}

} // namespace detail
} // namespace sim
} // namespace pcl_penalty_icp
