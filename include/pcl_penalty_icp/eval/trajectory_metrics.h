/**
 * \file trajectory_metrics.h
 * \brief Trajectory error metrics of an estimated T_map_scan trajectory against ground
 *        truth: absolute trajectory error (ATE, optionally after a Umeyama SE(3)
 *        alignment), relative pose error per travelled distance (RPE), loop-closure
 *        gap and pitch/roll error series along the track.
 *
 * Works on io::StampedPose vectors (read with io::readTum), so it judges the output
 * of any tool that writes TUM. Poses are associated by stamp: each estimated pose is
 * paired with the ground-truth pose of nearest stamp when |dt| <= max_dt.
 *
 * \code
 * const auto est = pcl_penalty_icp::io::readTum("run/trajectory.tum");
 * const auto gt = pcl_penalty_icp::io::readTum("dataset/groundtruth.tum");
 * const auto ate = pcl_penalty_icp::eval::absoluteTrajectoryError(est, gt, false);
 * const auto rpe = pcl_penalty_icp::eval::relativePoseError(est, gt, 100.0);
 * \endcode
 */
#pragma once

#include <pcl_penalty_icp/io/trajectory_io.h>

#include <Eigen/Geometry>

#include <cstddef>
#include <utility>
#include <vector>

namespace pcl_penalty_icp {
namespace eval {

/** \brief Default association tolerance (s). */
constexpr double kDefaultMaxStampDifference = 0.02;

/** \brief Indices (estimate, ground truth) of the poses paired by stamp, in the
 * estimate's order. Ground truth must be sorted by stamp (as readTum guarantees). */
std::vector<std::pair<std::size_t, std::size_t>>
associateByStamp(const std::vector<io::StampedPose>& estimate,
                 const std::vector<io::StampedPose>& ground_truth,
                 double max_dt = kDefaultMaxStampDifference);

/** \brief Absolute trajectory error over the associated poses. */
struct AteResult
{
  double rmse_position = 0.0;     ///< m
  double max_position = 0.0;      ///< m
  double rmse_rotation_deg = 0.0; ///< deg, angle of R_gt^T R_est
  double max_rotation_deg = 0.0;  ///< deg
  std::size_t matched = 0;        ///< associated pose pairs
  /** \brief T_gt_est applied to the estimate before the errors (identity unaligned). */
  Eigen::Isometry3d alignment = Eigen::Isometry3d::Identity();
};

/** \brief ATE of `estimate` against `ground_truth`. With `align_se3`, the estimate is
 * first moved by the rigid transform (Umeyama, no scale) that best fits its positions
 * onto the ground truth's (needs >= 3 non-collinear matched positions; with fewer the
 * estimate is left unaligned). No match: every field 0. */
AteResult absoluteTrajectoryError(const std::vector<io::StampedPose>& estimate,
                                  const std::vector<io::StampedPose>& ground_truth,
                                  bool align_se3,
                                  double max_dt = kDefaultMaxStampDifference);

/** \brief The unaligned ATE's position error split along an axis and across it. */
struct AteSplit
{
  double rmse_along = 0.0;  ///< m, the error's component along the axis
  double rmse_across = 0.0; ///< m, the rest (in the plane normal to the axis)
  std::size_t matched = 0;
};

/** \brief Position errors of `estimate` against `ground_truth` (unaligned, as
 * absoluteTrajectoryError without alignment) split along the unit `axis` and across
 * it: with the normal of a 2D ground truth's plane (io::fitTrajectoryPlane), the
 * height it does not measure and the horizontal error it does. rmse_along^2 +
 * rmse_across^2 is the ATE's rmse_position^2. Throws std::invalid_argument for an
 * axis that is not a finite non-zero vector (it is normalised). */
AteSplit absoluteTrajectoryErrorSplit(const std::vector<io::StampedPose>& estimate,
                                      const std::vector<io::StampedPose>& ground_truth,
                                      const Eigen::Vector3d& axis,
                                      double max_dt = kDefaultMaxStampDifference);

/** \brief Relative pose error over segments of a given travelled length. */
struct RpeResult
{
  double segment_length_m = 0.0;
  std::size_t segments = 0;              ///< segment pairs evaluated
  double rmse_translation = 0.0;         ///< m
  double mean_translation = 0.0;         ///< m
  double max_translation = 0.0;          ///< m
  double mean_translation_percent = 0.0; ///< 100 * mean / segment_length_m
  double rmse_rotation_deg = 0.0;        ///< deg
  double mean_rotation_deg = 0.0;        ///< deg
  double max_rotation_deg = 0.0;         ///< deg
};

/** \brief RPE per `segment_length_m` of ground-truth travelled distance (KITTI
 * style): for every associated pose i, j is the first later pose at least
 * `segment_length_m` further along the ground-truth track, and the error is
 * E = (T_gt_i^-1 T_gt_j)^-1 (T_est_i^-1 T_est_j). No alignment is needed (it is
 * invariant to a global rigid transform). No segment: every field 0. */
RpeResult relativePoseError(const std::vector<io::StampedPose>& estimate,
                            const std::vector<io::StampedPose>& ground_truth,
                            double segment_length_m,
                            double max_dt = kDefaultMaxStampDifference);

/** \brief The loop-closure gap (m): |(t_est_last - t_est_first) - (t_gt_last -
 * t_gt_first)| over the first and last associated pairs, i.e. how far the estimated
 * start-to-end displacement is from the true one (for a closed loop, how far the
 * estimate fails to come back). 0 with fewer than two matches. */
double loopClosureGap(const std::vector<io::StampedPose>& estimate,
                      const std::vector<io::StampedPose>& ground_truth,
                      double max_dt = kDefaultMaxStampDifference);

/** \brief The same gap as a vector (map frame, m), e.g. to see a vertical bend. */
Eigen::Vector3d loopClosureGapVector(const std::vector<io::StampedPose>& estimate,
                                     const std::vector<io::StampedPose>& ground_truth,
                                     double max_dt = kDefaultMaxStampDifference);

/** \brief Pitch error series: (ground-truth distance along the track in m, error in
 * deg) per associated pose. The error is the rotation R_est R_gt^T expressed in the
 * ground truth's heading frame (z up, x along the projection of the scan x axis on the
 * horizontal plane); pitch is the part about the lateral axis, positive nose up. A
 * constant tilt of the sensor mount cancels out. */
std::vector<std::pair<double, double>>
pitchErrorSeries(const std::vector<io::StampedPose>& estimate,
                 const std::vector<io::StampedPose>& ground_truth,
                 double max_dt = kDefaultMaxStampDifference);

/** \brief Roll error series, same frame; roll is the part about the heading axis,
 * positive right side down. */
std::vector<std::pair<double, double>>
rollErrorSeries(const std::vector<io::StampedPose>& estimate,
                const std::vector<io::StampedPose>& ground_truth,
                double max_dt = kDefaultMaxStampDifference);

/** \brief Root mean square of the error (second) of a series for distances in
 * [from_m, to_m]; 0 when none. */
double seriesRms(const std::vector<std::pair<double, double>>& series,
                 double from_m = 0.0,
                 double to_m = 1e300);

/** \brief How a trajectory's steps climb in its own scan frame: for each pair of
 * consecutive poses at least `min_step_m` apart, the elevation (deg) of the step
 * t_{k+1} - t_k seen in the scan frame of pose k, asin(z / |step|) with z the step's
 * component along that frame's z axis (up for a lidar). A vehicle moves along its
 * body, so the elevation is about the sensor's mounting tilt at every step, whatever
 * the slope of the road: a trajectory whose attitude and translation agree keeps it
 * constant. The mean of two trajectories of the same drive differs when one climbs
 * more than its own attitude says (a height drift the attitude does not show), and
 * the spread grows with attitude or height jitter. Steps shorter than `min_step_m`
 * (at rest the direction is noise) are skipped. */
std::vector<double> stepElevationDeg(const std::vector<io::StampedPose>& trajectory,
                                     double min_step_m = 0.5);

/** \brief Cumulative travelled distance (m) along a trajectory, one per pose. */
std::vector<double> travelledDistance(const std::vector<io::StampedPose>& trajectory);

} // namespace eval
} // namespace pcl_penalty_icp
