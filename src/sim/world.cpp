#include <pcl_penalty_icp/sim/world.h>

#include <algorithm>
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

} // namespace sim
} // namespace pcl_penalty_icp
