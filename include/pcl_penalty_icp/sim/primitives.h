/**
 * \file primitives.h
 * \brief The analytic surfaces the simulated world is made of, with exact ray
 *        intersection and point distance: vertical cylinders (trunks), capsules (branch
 *        whorl elements), yaw-oriented boxes (buildings) and triangles (terrain).
 *
 * All ray functions take a unit direction and return the ray parameter (= range) of
 * the first intersection in (t_min, t_max), or a negative value when there is none.
 * A ray starting inside a solid reports no hit (a real sensor sees nothing there).
 */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>

namespace pcl_penalty_icp {
namespace sim {

/** \brief Surface material, drives the simulated intensity. */
enum class Material : std::uint8_t {
  Snow = 0,
  Bark = 1,
  Foliage = 2,
  Wall = 3,
  Flake = 4
};

/** \brief A ray o + t d with |d| = 1. */
struct Ray
{
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
};

/** \brief A tree trunk: vertical cylinder between z0 and z1 (no caps). */
struct VerticalCylinder
{
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double z0 = 0.0;
  double z1 = 1.0;
  double radius = 0.1;
};

/** \brief A segment a-b swept by a sphere of `radius` (a branch with its foliage). */
struct Capsule
{
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::UnitX();
  double radius = 0.05;
};

/** \brief A box with vertical sides, rotated by `yaw` about z (a building). */
struct OrientedBox
{
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extent = Eigen::Vector3d::Ones();
  double yaw = 0.0; ///< rad
};

/** \brief Ray / vertical cylinder; `normal` receives the outward surface normal. */
double intersect(const Ray& ray,
                 const VerticalCylinder& c,
                 double t_min,
                 double t_max,
                 Eigen::Vector3d* normal = nullptr);

/** \brief Ray / capsule. */
double intersect(const Ray& ray,
                 const Capsule& c,
                 double t_min,
                 double t_max,
                 Eigen::Vector3d* normal = nullptr);

/** \brief Ray / oriented box (slab method in the box frame). */
double intersect(const Ray& ray,
                 const OrientedBox& b,
                 double t_min,
                 double t_max,
                 Eigen::Vector3d* normal = nullptr);

/** \brief Ray / triangle (both faces). */
double intersectTriangle(const Ray& ray,
                         const Eigen::Vector3d& p0,
                         const Eigen::Vector3d& p1,
                         const Eigen::Vector3d& p2,
                         double t_min,
                         double t_max,
                         Eigen::Vector3d* normal = nullptr);

/** \brief Euclidean distance from p to the cylinder's lateral surface. */
double distance(const Eigen::Vector3d& p, const VerticalCylinder& c);

/** \brief Euclidean distance from p to the capsule's surface (0 on it). */
double distance(const Eigen::Vector3d& p, const Capsule& c);

/** \brief Euclidean distance from p to the box's surface (inside: to the nearest face).
 */
double distance(const Eigen::Vector3d& p, const OrientedBox& b);

/** \brief Euclidean distance from p to the triangle. */
double distanceToTriangle(const Eigen::Vector3d& p,
                          const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c);

/** \brief Axis-aligned xy bounds of a primitive: (min x, min y, max x, max y). */
Eigen::Vector4d xyBounds(const VerticalCylinder& c);
Eigen::Vector4d xyBounds(const Capsule& c);
Eigen::Vector4d xyBounds(const OrientedBox& b);

/** \brief Highest z of a primitive. */
double topZ(const VerticalCylinder& c);
double topZ(const Capsule& c);
double topZ(const OrientedBox& b);

} // namespace sim
} // namespace pcl_penalty_icp
