/**
 * \file gaussian_refresh.h
 * \brief When the Gaussians of the map's registration points are (re)computed, and
 *        how: from their k nearest registration points within the Gaussian radius
 *        (Babin et al., FSR 2019, eq. 3: the covariance of each target point).
 */
#pragma once

#include <pcl_penalty_icp/mapper/change_counts.h>
#include <pcl_penalty_icp/mapper/cut_map_tree.h>
#include <pcl_penalty_icp/mapper/map_array.h>
#include <pcl_penalty_icp/mapper/target_point.h>
#include <pcl_penalty_icp/parallelism.h>
#include <pcl_penalty_icp/target_gaussians.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief The refresh policy of the stored Gaussians. A Gaussian is computed when its
 * point is gathered and has none final: a Gaussian from a full neighbourhood (k
 * points) is final; one computed with fewer is recomputed only once the registration
 * points counted around it (ChangeCounts) grew by a quarter, since a Gaussian changes
 * little until its neighbourhood does. A point closer than the Gaussian radius to the
 * gathering sphere misses part of its neighbourhood: computed, but again next time. */
class GaussianRefresh
{
public:
  GaussianRefresh(const GaussianEstimationParams& params,
                  const Parallelism& parallelism = Parallelism());

  /** \brief Refreshes the Gaussians of target points `refs` (positions `cloud`,
   * kd-tree `tree` on it, gathered within `radius` of `centre`, radius <= 0: the whole
   * map) in `targets` following the policy, and fills `out` with the stored Gaussian
   * of each ref. `xyz` are the map points (TargetPoint::point() indexes them). A
   * recomputed Gaussian keeps the side its normal faced; a first one faces `centre`
   * (the sensor), see orientAsBefore. */
  void refresh(const pcl::PointCloud<pcl::PointXYZ>& cloud,
               const CutMapTree& tree,
               const std::vector<TargetRef>& refs,
               const Eigen::Vector3d& centre,
               double radius,
               const MapArray<Eigen::Vector3f>& xyz,
               const ChangeCounts& changes,
               MapArray<TargetPoint>& targets,
               PointGaussians& out) const;

  const GaussianEstimationParams&
  params() const
  {
    return params_;
  }

private:
  /** \brief Indices into refs of the points to (re)compute; `around` gets each one's
   * count of registration points around it. */
  std::vector<std::ptrdiff_t> select(const std::vector<TargetRef>& refs,
                                     const MapArray<Eigen::Vector3f>& xyz,
                                     const ChangeCounts& changes,
                                     const MapArray<TargetPoint>& targets,
                                     std::vector<std::uint32_t>& around) const;

  GaussianEstimationParams params_;
  Parallelism parallelism_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
