/**
 * \file terrain.h
 * \brief The snow surface: a height grid triangulated into two triangles per cell.
 *
 * Cell (i, j) spans [x0 + i c, x0 + (i+1) c) x [y0 + j c, y0 + (j+1) c) and is split
 * along its (i,j)-(i+1,j+1) diagonal. height() interpolates on the same triangles, so
 * the surface the lidar sees, the one the platform rides on and the one
 * World::distanceToSurface() measures are one and the same.
 */
#pragma once

#include <pcl_penalty_icp/sim/primitives.h>

#include <functional>
#include <vector>

namespace pcl_penalty_icp {
namespace sim {

class Terrain
{
public:
  Terrain() = default;

  /** \brief nx x ny cells of size `cell` from corner (x0, y0), heights sampled from
   * `height_fn` at the (nx+1) x (ny+1) vertices. Throws std::invalid_argument on an
   * empty grid or a non-positive cell size. */
  Terrain(double x0,
          double y0,
          double cell,
          int nx,
          int ny,
          const std::function<double(double, double)>& height_fn);

  /** \brief Flat terrain at height z. */
  static Terrain flat(double x0, double y0, double cell, int nx, int ny, double z);

  double height(double x, double y) const;
  /** \brief Upward unit normal of the triangle under (x, y). */
  Eigen::Vector3d normal(double x, double y) const;

  double
  vertexHeight(int i, int j) const
  {
    return h_[static_cast<std::size_t>(j) * (nx_ + 1) + i];
  }
  /** \brief Lowest / highest vertex of cell (i, j). */
  double cellMin(int i, int j) const;
  double cellMax(int i, int j) const;

  /** \brief The two triangles of cell (i, j): ray parameter of the first hit or -1. */
  double intersectCell(const Ray& ray,
                       int i,
                       int j,
                       double t_min,
                       double t_max,
                       Eigen::Vector3d* normal) const;
  /** \brief Exact distance from p to the two triangles of cell (i, j). */
  double distanceToCell(const Eigen::Vector3d& p, int i, int j) const;

  double
  x0() const
  {
    return x0_;
  }
  double
  y0() const
  {
    return y0_;
  }
  double
  cellSize() const
  {
    return cell_;
  }
  int
  nx() const
  {
    return nx_;
  }
  int
  ny() const
  {
    return ny_;
  }
  /** \brief Cell index containing x (may be outside [0, nx)). */
  int cellX(double x) const;
  int cellY(double y) const;
  bool
  inside(int i, int j) const
  {
    return i >= 0 && j >= 0 && i < nx_ && j < ny_;
  }

private:
  Eigen::Vector3d vertex(int i, int j) const;

  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<double> h_;
};

} // namespace sim
} // namespace pcl_penalty_icp
