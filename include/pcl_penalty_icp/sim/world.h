/**
 * \file world.h
 * \brief The simulated world: snow terrain, tree trunks, branch-whorl crowns and
 *        buildings, with a uniform 2D grid (the terrain cells) for fast ray casting
 *        and exact point-to-surface distance queries.
 */
#pragma once

#include <pcl_penalty_icp/sim/primitives.h>
#include <pcl_penalty_icp/sim/terrain.h>

#include <cstdint>
#include <vector>

namespace pcl_penalty_icp {
namespace sim {

/** \brief A ray's first intersection. */
struct RayHit
{
  bool hit = false;
  double range = 0.0; ///< ray parameter (m, unit direction)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Material material = Material::Snow;
};

/** \brief A generated tree (for tests and statistics; its geometry is in the world). */
struct Tree
{
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double base_z = 0.0;
  double height = 10.0;
  double trunk_radius = 0.1;
};

class World
{
public:
  World() = default;
  /** \brief Builds the acceleration grid over `terrain`'s cells; primitives outside
   * the terrain's xy extent are clipped to it. */
  World(Terrain terrain,
        std::vector<VerticalCylinder> trunks,
        std::vector<Capsule> capsules,
        std::vector<OrientedBox> boxes,
        std::vector<Tree> trees = {});

  /** \brief First hit of `ray` (unit direction) within (t_min, t_max). */
  RayHit castRay(const Ray& ray, double t_max, double t_min = 1e-6) const;

  /** \brief The same by testing every primitive and terrain cell (for tests). */
  RayHit castRayBruteForce(const Ray& ray, double t_max, double t_min = 1e-6) const;

  /** \brief Distance from p to the nearest true surface (terrain, trunk, crown
   * element, building); exact, searched outwards over the grid. */
  double distanceToSurface(const Eigen::Vector3d& p) const;

  /** \brief Fraction (0..1) of a fixed pattern of 25 sky directions (elevation 20-90
   * deg) from p that hit something within 80 m: the local canopy / building
   * occlusion that degrades GNSS. */
  double skyOcclusion(const Eigen::Vector3d& p) const;

  const Terrain&
  terrain() const
  {
    return terrain_;
  }
  const std::vector<VerticalCylinder>&
  trunks() const
  {
    return trunks_;
  }
  const std::vector<Capsule>&
  capsules() const
  {
    return capsules_;
  }
  const std::vector<OrientedBox>&
  boxes() const
  {
    return boxes_;
  }
  const std::vector<Tree>&
  trees() const
  {
    return trees_;
  }
  double
  maxZ() const
  {
    return z_max_;
  }
  double
  minZ() const
  {
    return z_min_;
  }

private:
  enum : std::uint32_t { kTrunk = 0, kCapsule = 1, kBox = 2, kTypeShift = 30 };

  double intersectRef(std::uint32_t ref,
                      const Ray& ray,
                      double t_min,
                      double t_max,
                      Eigen::Vector3d* n,
                      Material* m) const;
  double distanceRef(std::uint32_t ref, const Eigen::Vector3d& p) const;
  std::size_t
  cellIndex(int i, int j) const
  {
    return static_cast<std::size_t>(j) * terrain_.nx() + i;
  }

  Terrain terrain_;
  std::vector<VerticalCylinder> trunks_;
  std::vector<Capsule> capsules_;
  std::vector<OrientedBox> boxes_;
  std::vector<Tree> trees_;
  std::vector<std::uint32_t> cell_offset_;      ///< CSR offsets, one per cell + 1
  std::vector<std::uint32_t> cell_refs_;        ///< type << 30 | index
  std::vector<float> cell_zmax_;                ///< highest surface in each cell
  std::vector<Eigen::Vector4d> capsule_bounds_; ///< bounding sphere (centre, radius)
  double z_min_ = 0.0, z_max_ = 0.0;
};

} // namespace sim
} // namespace pcl_penalty_icp
