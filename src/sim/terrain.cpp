#include <pcl_penalty_icp/sim/terrain.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace sim {

Terrain::Terrain(double x0,
                 double y0,
                 double cell,
                 int nx,
                 int ny,
                 const std::function<double(double, double)>& height_fn)
: x0_(x0)
, y0_(y0)
, cell_(cell)
, nx_(nx)
, ny_(ny)
{
  if (!(cell > 0.0))
    throw std::invalid_argument("sim::Terrain: cell size must be > 0");
  if (nx <= 0 || ny <= 0)
    throw std::invalid_argument("sim::Terrain: the grid must have at least one cell");
  h_.resize(static_cast<std::size_t>(nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      h_[static_cast<std::size_t>(j) * (nx + 1) + i]
          = height_fn(x0 + i * cell, y0 + j * cell);
}

Terrain
Terrain::flat(double x0, double y0, double cell, int nx, int ny, double z)
{
  return Terrain(x0, y0, cell, nx, ny, [z](double, double) { return z; });
}

int
Terrain::cellX(double x) const
{
  return static_cast<int>(std::floor((x - x0_) / cell_));
}

int
Terrain::cellY(double y) const
{
  return static_cast<int>(std::floor((y - y0_) / cell_));
}

Eigen::Vector3d
Terrain::vertex(int i, int j) const
{
  return {x0_ + i * cell_, y0_ + j * cell_, vertexHeight(i, j)};
}

double
Terrain::height(double x, double y) const
{
  const int i = std::clamp(cellX(x), 0, nx_ - 1);
  const int j = std::clamp(cellY(y), 0, ny_ - 1);
  const double fx = std::clamp((x - x0_) / cell_ - i, 0.0, 1.0);
  const double fy = std::clamp((y - y0_) / cell_ - j, 0.0, 1.0);
  const double h00 = vertexHeight(i, j), h10 = vertexHeight(i + 1, j);
  const double h01 = vertexHeight(i, j + 1), h11 = vertexHeight(i + 1, j + 1);
  if (fx >= fy)
    return h00 + fx * (h10 - h00) + fy * (h11 - h10);
  return h00 + fy * (h01 - h00) + fx * (h11 - h01);
}

Eigen::Vector3d
Terrain::normal(double x, double y) const
{
  const int i = std::clamp(cellX(x), 0, nx_ - 1);
  const int j = std::clamp(cellY(y), 0, ny_ - 1);
  const double fx = (x - x0_) / cell_ - i, fy = (y - y0_) / cell_ - j;
  const double h00 = vertexHeight(i, j), h10 = vertexHeight(i + 1, j);
  const double h01 = vertexHeight(i, j + 1), h11 = vertexHeight(i + 1, j + 1);
  double gx, gy;
  if (fx >= fy) {
    gx = (h10 - h00) / cell_;
    gy = (h11 - h10) / cell_;
  } else {
    gx = (h11 - h01) / cell_;
    gy = (h01 - h00) / cell_;
  }
  return Eigen::Vector3d(-gx, -gy, 1.0).normalized();
}

double
Terrain::cellMin(int i, int j) const
{
  return std::min({vertexHeight(i, j),
                   vertexHeight(i + 1, j),
                   vertexHeight(i, j + 1),
                   vertexHeight(i + 1, j + 1)});
}

double
Terrain::cellMax(int i, int j) const
{
  return std::max({vertexHeight(i, j),
                   vertexHeight(i + 1, j),
                   vertexHeight(i, j + 1),
                   vertexHeight(i + 1, j + 1)});
}

double
Terrain::intersectCell(const Ray& ray,
                       int i,
                       int j,
                       double t_min,
                       double t_max,
                       Eigen::Vector3d* normal) const
{
  const Eigen::Vector3d p00 = vertex(i, j), p10 = vertex(i + 1, j);
  const Eigen::Vector3d p01 = vertex(i, j + 1), p11 = vertex(i + 1, j + 1);
  Eigen::Vector3d n;
  double best
      = intersectTriangle(ray, p00, p10, p11, t_min, t_max, normal ? &n : nullptr);
  if (best > 0.0 && normal)
    *normal = n;
  const double t2 = intersectTriangle(
      ray, p00, p11, p01, t_min, best > 0.0 ? best : t_max, normal ? &n : nullptr);
  if (t2 > 0.0) {
    best = t2;
    if (normal)
      *normal = n;
  }
  if (best > 0.0 && normal && normal->z() < 0.0)
    *normal = -*normal;
  return best;
}

double
Terrain::distanceToCell(const Eigen::Vector3d& p, int i, int j) const
{
  const Eigen::Vector3d p00 = vertex(i, j), p10 = vertex(i + 1, j);
  const Eigen::Vector3d p01 = vertex(i, j + 1), p11 = vertex(i + 1, j + 1);
  return std::min(distanceToTriangle(p, p00, p10, p11),
                  distanceToTriangle(p, p00, p11, p01));
}

} // namespace sim
} // namespace pcl_penalty_icp
