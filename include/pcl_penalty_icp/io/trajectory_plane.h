/**
 * \file trajectory_plane.h
 * \brief The plane a trajectory's positions lie in, for ground truths from a 2D
 *        localization: nuScenes localizes in x, y and yaw and sets z to 0 (its
 *        devkit's documentation), so its poses, seen from any one of them, lie in one
 *        plane tilted by the sensor's mount, and their height is not a measurement.
 */
#pragma once

#include <pcl_penalty_icp/io/trajectory_io.h>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief Least-squares plane of a trajectory's positions. */
struct TrajectoryPlane
{
  /// Unit normal, with normal.z() >= 0 (the up side of the trajectory's frame).
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double rms_m = 0.0; ///< RMS distance of the positions to the plane
  double max_m = 0.0; ///< largest distance
  /// The positions span no plane (fewer than three, on one line within 1 mm, or
  /// spread across their line less than ten times as much as off any plane, so that
  /// the plane's turn about the line would be their noise): the normal is then the
  /// frame's z made perpendicular to the line (z itself for fewer than two distinct
  /// positions, x for a vertical line).
  bool degenerate = false;
};

/** \brief The plane of `trajectory`'s positions (non-finite ones skipped). */
TrajectoryPlane fitTrajectoryPlane(const std::vector<StampedPose>& trajectory);

} // namespace io
} // namespace pcl_penalty_icp
