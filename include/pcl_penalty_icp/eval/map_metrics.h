/**
 * \file map_metrics.h
 * \brief Local map crispness without ground truth (mean map entropy, mean plane
 *        thickness) and, in simulation, the distance of each map point to the true
 *        world surface.
 *
 * Mean map entropy (Droeschel et al.): for each point, the covariance Sigma of its
 * neighbours within `radius` gives h = 0.5 ln det(2 pi e Sigma); a blurry (doubled,
 * misaligned) map has fatter neighbourhoods and a higher entropy. Mean plane thickness:
 * the mean of sqrt(l1), the standard deviation across the local plane, over
 * neighbourhoods that are planar. Both use a pcl::KdTreeFLANN and OpenMP; with
 * max_samples > 0 a map bigger than that is evaluated at max_samples points taken
 * with a fixed stride (deterministic), neighbourhoods still from the whole map.
 */
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <string>

namespace pcl_penalty_icp {
namespace eval {

/** \brief Fewest neighbours (the point included) for a neighbourhood to count. */
constexpr int kMinNeighbourhood = 5;

/** \brief Mean over the (sampled) points of 0.5 ln det(2 pi e Sigma) of their radius
 * neighbourhood (nats; lower is crisper). Points with fewer than kMinNeighbourhood
 * neighbours or a singular covariance are skipped. NaN when no point qualifies. */
double meanMapEntropy(const pcl::PointCloud<pcl::PointXYZ>& map,
                      double radius,
                      std::size_t max_samples = 0);

/** \brief When a neighbourhood is planar: eigenvalues l1 <= l2 <= l3 with
 * l2 >= min_l2_over_l3 * l3 (spread in two directions, not a line) and
 * l1 <= max_l1_over_l2 * l2 (thin across). */
struct PlanarityParams
{
  double min_l2_over_l3 = 0.2;
  double max_l1_over_l2 = 0.25;
};

/** \brief Result of a plane-thickness evaluation. */
struct PlaneThicknessStats
{
  double mean_thickness = 0.0;   ///< m, mean sqrt(l1) of the planar neighbourhoods
  double median_thickness = 0.0; ///< m
  std::size_t evaluated = 0;     ///< sampled points with a neighbourhood
  std::size_t planar = 0;        ///< of which planar
};

/** \brief Mean sqrt(l1) (m) over the planar radius neighbourhoods of the (sampled)
 * points; NaN when none is planar. */
double meanPlaneThickness(const pcl::PointCloud<pcl::PointXYZ>& map,
                          double radius,
                          std::size_t max_samples = 0);

/** \brief The same with the planarity test and the full statistics. */
PlaneThicknessStats planeThickness(const pcl::PointCloud<pcl::PointXYZ>& map,
                                   double radius,
                                   std::size_t max_samples,
                                   const PlanarityParams& planarity);

/** \brief Distances of map points to the true surface. */
struct SurfaceDistanceStats
{
  std::size_t count = 0;    ///< finite points evaluated
  double mean = 0.0;        ///< m
  double rmse = 0.0;        ///< m
  double median = 0.0;      ///< m
  double p95 = 0.0;         ///< m, 95th percentile
  double max = 0.0;         ///< m
  double within_5cm = 0.0;  ///< fraction of points closer than 5 cm
  double within_10cm = 0.0; ///< fraction of points closer than 10 cm
};

/** \brief Calls `distance_to_true_surface` (m, >= 0; e.g. the simulator's
 * World::distanceToSurface) on every finite map point — or on max_samples of them
 * taken with a fixed stride — in parallel (OpenMP), so the callable must be safe to
 * call concurrently. Empty map: all zero. */
SurfaceDistanceStats surfaceDistance(
    const pcl::PointCloud<pcl::PointXYZ>& map,
    const std::function<double(const Eigen::Vector3d&)>& distance_to_true_surface,
    std::size_t max_samples = 0);

/** \brief Reads a map as PointXYZ from a .pcd or .ply file (any fields; x y z kept,
 * non-finite points dropped). Throws std::runtime_error naming the file. */
pcl::PointCloud<pcl::PointXYZ>::Ptr loadMapCloud(const std::string& path);

} // namespace eval
} // namespace pcl_penalty_icp
