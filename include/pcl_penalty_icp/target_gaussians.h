/**
 * \file target_gaussians.h
 * \brief Per-point Gaussians (mean = the point, covariance from its neighbourhood),
 *        kept eigen-decomposed for the point-to-Gaussian cost (eq. 3).
 */
#pragma once

#include <pcl_penalty_icp/parallelism.h>
#include <pcl_penalty_icp/search/batch_kd_tree.h>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <type_traits>
#include <vector>

namespace pcl_penalty_icp {

/** \brief A point's Gaussian: unit eigenvectors n1, n2, n3 (columns) with clamped
 * eigenvalues l1 <= l2 <= l3 of its covariance. n1 is the surface normal. */
struct PointGaussian
{
  Eigen::Matrix3f eigenvectors = Eigen::Matrix3f::Identity();
  Eigen::Vector3f eigenvalues = Eigen::Vector3f::Ones();
  bool valid = false; ///< false: too few neighbours or degenerate; never used

  /** \brief The (clamped) covariance N diag(l) N^T. */
  Eigen::Matrix3d covariance() const;
};

using PointGaussians = std::vector<PointGaussian>;
using PointGaussiansPtr = pcl::shared_ptr<PointGaussians>;
using PointGaussiansConstPtr = pcl::shared_ptr<const PointGaussians>;

/** \brief How neighbourhoods are chosen and eigenvalues clamped.
 *
 * Clamp: a perfectly flat neighbourhood has l1 = 0, which would
 * give an infinite weight 1/l1. Every eigenvalue is raised to
 * max(min_eigenvalue, min_eigenvalue_ratio * l3): the first bounds the weight of a
 * perfect plane (default (1 cm)^2, i.e. at most 1e4 m^-2), the second keeps the
 * decomposition well conditioned for large neighbourhoods. */
struct GaussianEstimationParams
{
  int k_neighbours = 20;        ///< k nearest neighbours (k > 0)
  double radius = 0.0;          ///< m; > 0: only neighbours within it are used
  int min_neighbours = 6;       ///< fewer valid neighbours: Gaussian invalid
  double min_eigenvalue = 1e-4; ///< m^2
  double min_eigenvalue_ratio = 1e-3;
};

/** \brief Gaussian from a covariance: symmetric eigen solver, then the clamp.
 * Invalid when the covariance is not finite. */
PointGaussian gaussianFromCovariance(const Eigen::Matrix3d& covariance,
                                     const GaussianEstimationParams& params = {});

/** \brief A plane-like Gaussian around a known normal (e.g. from the point's
 * normal_x/y/z): variance `normal_variance` along n, `tangent_variance` across it. */
PointGaussian gaussianFromNormal(const Eigen::Vector3f& normal,
                                 double normal_variance,
                                 double tangent_variance);

/** \brief Turns g's normal n1 to face `viewpoint` from the point `p`
 * (n1 . (viewpoint - p) >= 0), as pcl::flipNormalTowardsViewpoint does for a
 * normal; n2 turns with it, so the eigenvectors stay a rotation. The Gaussian itself
 * (its covariance) is unchanged: only the side its surface was seen from is recorded,
 * for setRejectBackFaces. */
void orientTowards(PointGaussian& g,
                   const Eigen::Vector3f& p,
                   const Eigen::Vector3f& viewpoint);

/** \brief Turns g's normal n1 to agree with `normal` (n1 . normal >= 0): a
 * recomputed Gaussian keeps the side its point was first seen from. */
void orientLike(PointGaussian& g, const Eigen::Vector3f& normal);

/** \brief The k nearest neighbours of every point of one cloud, kept from the
 * Gaussians' search. They certify a nearest-neighbour query near a known point without
 * a tree search (CorrespondenceEstimationOMP::setNeighbourGraph): the list of point j
 * holds every point closer to q_j than its k-th neighbour, so for a query p the
 * candidate b of that list nearest to p is p's nearest neighbour in the whole cloud
 * when |p - q_j| + |p - q_b| < reach(j) (the ball around p through q_b lies inside the
 * ball the list covers). */
struct NeighbourGraph
{
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  int k = 0;                             ///< entries per point
  std::vector<std::uint32_t> neighbours; ///< k per point, closest first (itself first)
  /** \brief Per point: distance (m) of its k-th neighbour; +inf when the list holds the
   * whole cloud; 0 (certifies nothing) for a non-finite point. */
  std::vector<float> reach;

  std::size_t
  size() const
  {
    return reach.size();
  }
};
using NeighbourGraphPtr = pcl::shared_ptr<NeighbourGraph>;
using NeighbourGraphConstPtr = pcl::shared_ptr<const NeighbourGraph>;

/** \brief Computes one Gaussian per point of `cloud` from its k nearest neighbours in
 * `search` (built on `cloud`), a block of points per query, in parallel with OpenMP
 * (`parallelism`: thread count, and serial below min_points_for_threads_gaussians).
 * Non-finite points get invalid ones. Each normal n1 faces the cloud's
 * `sensor_origin_` (orientTowards), as pcl::NormalEstimation orients normals. With
 * `graph`, the neighbour lists are kept there (only meaningful for an exact search over
 * the whole cloud). */
template <typename PointT>
void computePointGaussians(const pcl::PointCloud<PointT>& cloud,
                           const BatchSearch<PointT>& search,
                           const GaussianEstimationParams& params,
                           PointGaussians& out,
                           const Parallelism& parallelism = {},
                           NeighbourGraph* graph = nullptr);

/** \brief Same with a PCL search method built on `cloud` (a pcl::KdTreeFLANN or
 * pcl::search::Search), queried one point at a time (same neighbourhoods as a
 * BatchKdTree, ~3x slower for k = 20 on a 6k-point cloud). */
template <typename PointT,
          typename SearchT,
          std::enable_if_t<!std::is_base_of_v<BatchSearch<PointT>, SearchT>, int> = 0>
void computePointGaussians(const pcl::PointCloud<PointT>& cloud,
                           const SearchT& tree,
                           const GaussianEstimationParams& params,
                           PointGaussians& out,
                           const Parallelism& parallelism = {});

/** \brief Same, building its own BatchKdTree. */
template <typename PointT>
void computePointGaussians(const typename pcl::PointCloud<PointT>::ConstPtr& cloud,
                           const GaussianEstimationParams& params,
                           PointGaussians& out,
                           const Parallelism& parallelism = {});

/** \brief The median l1 of the valid Gaussians (0 when none). */
double medianSmallestEigenvalue(const PointGaussians& gaussians);

/** \brief The map's squared plane thickness, whose inverse is the default scale s of
 * eq. 7 (s = 1/l1, the inverse variance of a point's distance to its local
 * plane): the median l1 over the planar Gaussians (l1 < planar_ratio * l2).
 *
 * Only planar neighbourhoods measure plane thickness: in a forest most Gaussians sit on
 * trunks, branches and needles, whose l1 is their size, not the sensor noise (on the
 * simulated `mini` forest the median l1 over all is (0.15 m)^2 and over the planar ones
 * (2 cm)^2). With fewer than `min_fraction` of the valid Gaussians planar, the median
 * over all of them is returned; 0 when none is valid. */
double medianPlaneVariance(const PointGaussians& gaussians,
                           double planar_ratio = 0.1,
                           double min_fraction = 0.05);

} // namespace pcl_penalty_icp

#include <pcl_penalty_icp/impl/target_gaussians.hpp>
