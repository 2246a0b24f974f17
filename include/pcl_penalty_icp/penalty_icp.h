/**
 * \file penalty_icp.h
 * \brief PenaltyIterativeClosestPoint: pcl::IterativeClosestPoint with the
 *        point-to-Gaussian cost and penalty correspondences of Babin et al.,
 *        "Large-scale 3D Mapping of Subarctic Forests" (FSR 2019).
 */
#pragma once

#include <pcl_penalty_icp/correspondence_estimation_omp.h>
#include <pcl_penalty_icp/penalty.h>
#include <pcl_penalty_icp/pose_covariance.h>
#include <pcl_penalty_icp/robust_kernel.h>
#include <pcl_penalty_icp/target_gaussians.h>
#include <pcl_penalty_icp/transformation_estimation_point_to_gaussian.h>
#include <pcl_penalty_icp/weighting.h>

#include <pcl/registration/icp.h>

#include <limits>
#include <vector>

namespace pcl_penalty_icp {

/** \brief One ICP iteration, as recorded in the trace. */
struct IterationRecord
{
  int iteration = 0;
  std::size_t correspondences = 0; ///< after rejectors
  std::size_t back_faces = 0;      ///< dropped by setRejectBackFaces before them
  double cost = 0.0;               ///< J (eq. 4 / 7) before the step
  double point_cost = 0.0;
  double penalty_cost = 0.0;
  double objective = 0.0;        ///< EstimateDiagnostics::objective before the step
  double step_translation = 0.0; ///< m, of the increment
  double step_rotation = 0.0;    ///< rad, of the increment
  double step_motion = 0.0;      ///< m, RMS displacement of the source points by it
  int rank = 0;                  ///< constrained directions of the step
  double kernel_scale = 0.0;     ///< EstimateDiagnostics::kernel_scale
};

/** \brief Drop-in replacement for pcl::IterativeClosestPoint with point-to-Gaussian
 * cost and penalties.
 *
 * The loop is pcl::IterativeClosestPoint's (correspondences -> rejectors -> minimum
 * count -> estimate on the transformed source -> compose -> convergence criteria), so
 * every PCL setter, correspondence rejector and convergence criterion keeps its
 * meaning. The default estimator is TransformationEstimationPointToGaussian; target
 * Gaussians are computed once per setInputTarget (k nearest neighbours in the target's
 * KdTreeFLANN, optionally within a radius) or supplied with setTargetGaussians().
 *
 * Convergence rule. The loop stops at the first of: PCL's convergence criteria
 * (maximum iterations, transformation epsilon, rotation epsilon, relative MSE), or,
 * with the built-in estimator and setStopWhenObjectiveRises(true), the objective not
 * decreasing: at iteration k the
 * estimator evaluates the robust objective J_k (EstimateDiagnostics::objective, eq. 4
 * with the kernel's rho) at the current pose with the fresh correspondences; when
 * J_k >= J_{k-1}, the last step did not lower it, the pose of iteration k-1 is
 * returned and align() reports convergence (state CONVERGENCE_CRITERIA_REL_MSE). Why:
 * the nearest-neighbour matching minimises point-to-point distance, not the cost, so
 * ICP with point-to-plane terms is not a descent method. Near the optimum, steps of a
 * millimetre move source points from one target point's Voronoi cell to the next,
 * whose plane (its own PCA normal through its own position) is offset by the
 * surface's roughness: the residuals jump, the objective goes up and down and the
 * steps keep that size (measured on the outdoor pair at 0.25 m: 5-10% of the matches
 * change per iteration, 1 mm / 0.02 deg steps, for 10 iterations) instead of falling
 * below the transformation epsilon. The pose with the lowest objective is the fixed
 * point of the discrete problem. The Gaussian modes, whose tangential terms follow
 * the matching's point-to-point metric, usually meet the epsilon first.
 *
 * \code
 * // pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;   // before
 * pcl_penalty_icp::PenaltyIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
 * icp.setInputSource(scan);
 * icp.setInputTarget(map);
 * icp.setMaxCorrespondenceDistance(1.0);
 * icp.setMaximumIterations(30);
 * icp.setPenalties({pcl_penalty_icp::makeGnssPenalty(gnss_enu, gnss_cov, lever_arm)});
 * pcl::PointCloud<pcl::PointXYZ> aligned;
 * icp.align(aligned, T_map_scan_prior);
 * Eigen::Matrix4f T_map_scan = icp.getFinalTransformation();
 * \endcode
 */
template <typename PointSource, typename PointTarget, typename Scalar = float>
class PenaltyIterativeClosestPoint
: public pcl::IterativeClosestPoint<PointSource, PointTarget, Scalar>
{
public:
  using Base = pcl::IterativeClosestPoint<PointSource, PointTarget, Scalar>;
  using Ptr
      = pcl::shared_ptr<PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>>;
  using ConstPtr = pcl::shared_ptr<
      const PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>>;
  using Estimator
      = TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>;
  using PointCloudSource = typename Base::PointCloudSource;
  using PointCloudSourcePtr = typename Base::PointCloudSourcePtr;
  using PointCloudSourceConstPtr = typename Base::PointCloudSourceConstPtr;
  using PointCloudTarget = typename Base::PointCloudTarget;
  using PointCloudTargetConstPtr = typename Base::PointCloudTargetConstPtr;
  using Matrix4 = typename Base::Matrix4;

  PenaltyIterativeClosestPoint();
  ~PenaltyIterativeClosestPoint() override = default;

  using Base::getClassName;

  void setInputSource(const PointCloudSourceConstPtr& cloud) override;
  /** \brief Sets the target; its Gaussians are recomputed at the next align() (and
   * caller-supplied Gaussians are dropped). */
  void setInputTarget(const PointCloudTargetConstPtr& cloud) override;

  /** \brief Caller-supplied target Gaussians, one per target point (call after
   * setInputTarget). A size mismatch is reported at align() and fails it. */
  void setTargetGaussians(const PointGaussiansConstPtr& gaussians);

  /** \brief A caller's neighbour search built on the target (e.g. a map that keeps
   * its kd-tree between scans), used for the target Gaussians and the correspondences
   * while its input cloud is the target; null drops it. Registration's own kd-tree of
   * the target is then not built (force_no_recompute), so getFitnessScore() below
   * answers through the same search. */
  void setTargetSearch(const typename BatchSearch<PointTarget>::ConstPtr& search);

  /** \brief pcl::Registration::getFitnessScore (mean squared distance of the aligned
   * source points to their nearest target points, those within `max_range`), through
   * the target search used by align(); non-finite source points are skipped.
   * std::numeric_limits<double>::max() when no point counts. */
  double getFitnessScore(double max_range = std::numeric_limits<double>::max());
  using Base::getFitnessScore;
  /** \brief The target Gaussians in use (computed or supplied); may be null before
   * the first align(). */
  PointGaussiansConstPtr
  getTargetGaussians() const
  {
    return target_gaussians_;
  }
  void setGaussianEstimationParams(const GaussianEstimationParams& params);

  /** \brief Thread count and minimum job sizes for the target (and source) Gaussians,
   * the correspondence search and the normal-equation sums; passed on to the built-in
   * correspondence estimator and estimator. Throws std::invalid_argument for invalid
   * values (Parallelism::validate). The result is bit-identical for any setting. */
  void setParallelism(const Parallelism& parallelism);
  const Parallelism&
  getParallelism() const
  {
    return parallelism_;
  }
  const GaussianEstimationParams&
  getGaussianEstimationParams() const
  {
    return gaussian_params_;
  }

  /** \brief Penalties for the next align() (eq. 4): point_map in the target frame,
   * point_scan in the source frame. */
  void setPenalties(const Penalties& penalties);
  void
  clearPenalties()
  {
    setPenalties({});
  }
  const Penalties&
  getPenalties() const
  {
    return *penalties_;
  }

  void
  setCostMode(CostMode mode)
  {
    mode_ = mode;
  }
  CostMode
  getCostMode() const
  {
    return mode_;
  }
  /** \brief Weighting::Paper (the default: eq. 4 / eq. 7, normalised) or
   * Weighting::Information (each term with its own variance, summed; the final Hessian
   * is then the pose's information matrix), for the built-in estimator. */
  void
  setWeighting(Weighting weighting)
  {
    weighting_ = weighting;
  }
  Weighting
  getWeighting() const
  {
    return weighting_;
  }
  /** \brief The noise model of Weighting::Information; throws std::invalid_argument
   * (InformationWeighting::validate) and keeps the previous one for invalid values. */
  void
  setInformationWeighting(const InformationWeighting& information)
  {
    information.validate();
    information_ = information;
  }
  const InformationWeighting&
  getInformationWeighting() const
  {
    return information_;
  }
  /** \brief s of eq. 7 (m^-2); 0 (the default) picks 1 / medianPlaneVariance() of the
   * target Gaussians, the inverse squared plane thickness of the map. */
  void
  setScale(double s)
  {
    scale_ = s;
  }
  /** \brief The scale used by the last align(). */
  double
  getScale() const
  {
    return effective_scale_;
  }
  void
  setRobustKernel(const RobustKernel& kernel)
  {
    kernel_ = kernel;
  }
  const RobustKernel&
  getRobustKernel() const
  {
    return kernel_;
  }
  /** \brief Per-source-point weights (indexed like the source cloud), multiplied into
   * the robust weight w of eq. 7; null (the default) means 1 for every point. */
  void
  setSourceWeights(const pcl::shared_ptr<const std::vector<float>>& weights)
  {
    source_weights_ = weights;
  }
  /** \brief Drops, after each correspondence search and before the PCL rejectors, a
   * correspondence whose target surface the source point sees from behind (default
   * off, PCL's behaviour): the ray from the source's sensor (its `sensor_origin_`,
   * moved by the current estimate) to the point runs along the target Gaussian's
   * normal n1, n1 . (p - sensor) > 0. Both sides of a trunk, a car or a thin wall lie
   * within a correspondence distance of each other; a sensor that has driven past sees
   * the far side, and matching it to the near side pulls the scan back by the
   * object's thickness. Needs target Gaussians whose n1 faces the side they were
   * seen from: computePointGaussians turns n1 towards the target's `sensor_origin_`
   * (as pcl::NormalEstimation turns normals), target normals are taken with their
   * sign, and the mapper turns each map point's towards the sensor that inserted it.
   * A target merged from several viewpoints with one sensor_origin_ has no such
   * normals: leave this off for it. */
  void
  setRejectBackFaces(bool on)
  {
    reject_back_faces_ = on;
  }
  bool
  getRejectBackFaces() const
  {
    return reject_back_faces_;
  }
  /** \brief The stop rule of the class comment (default off, PCL's behaviour): the loop
   * ends, converged, at the first iteration whose objective is not below the previous
   * one, and the previous pose is returned. Meant for a good initial guess: far from
   * the optimum, correspondences entering the distance threshold can raise the mean
   * objective of a step that helped (the mapper's poor-first-fix case stops too early
   * with it), so it is not the default. */
  void
  setStopWhenObjectiveRises(bool on)
  {
    stop_when_objective_rises_ = on;
  }
  bool
  getStopWhenObjectiveRises() const
  {
    return stop_when_objective_rises_;
  }
  /** \brief A convergence rule on what a step does to the scan, not on its matrix
   * (default 0: off, PCL's criteria alone). The loop ends, converged, after a step
   * whose RMS displacement of the finite source points (IterationRecord::step_motion)
   * is at most `m` metres and whose rotation is within setTransformationRotationEpsilon
   * (when set). PCL's translation criterion measures the increment's translation about
   * the frame's origin, which a rotation far from the origin inflates: in a map frame
   * the same scan then iterates longer the farther it is from the origin, and near it
   * stops while the points still move by the rotation times the scan's extent. */
  void
  setStepMotionEpsilon(double m)
  {
    step_motion_epsilon_ = m;
  }
  double
  getStepMotionEpsilon() const
  {
    return step_motion_epsilon_;
  }
  /** \brief Targets with fewer points fail align() (hasConverged() == false). */
  void
  setMinTargetPoints(std::size_t n)
  {
    min_target_points_ = n;
  }

  /** \brief The 6x6 Hessian at the final pose, with the correspondences found at that
   * pose (the built-in estimator's EstimateDiagnostics::hessian), parametrised as
   * [rotation (rad) about getFinalHessianCentre(); translation (m)]. Under
   * Weighting::Information it is the information matrix of the pose; under
   * Weighting::Paper it is normalised (eq. 4) and its scale arbitrary. When the loop
   * ends after a step (PCL's criteria), align() searches the correspondences once more
   * at the final pose for it (the stop rule returns a pose whose Hessian it has). Zero
   * when the
   * estimator was replaced, and after an align() that failed before its first
   * estimate; after one that ran out of correspondences, the Hessian of its last
   * estimate. */
  const Matrix6d&
  getFinalHessian() const
  {
    return final_hessian_;
  }
  const Eigen::Vector3d&
  getFinalHessianCentre() const
  {
    return final_hessian_centre_;
  }
  /** \brief The 6x6 covariance of the final pose, poseCovariance(getFinalHessian()):
   * [rotation (rad) about getFinalHessianCentre(); translation (m)], the increment x
   * of NormalEquations that would take the final pose to the true one
   * (T_true = incrementToTransform(x, c) T_final). Directions without information get
   * kUnconstrainedVariance (1e6 m^2, see poseCovariance), never NaN. Only meaningful
   * under Weighting::Information (and as good as its noise model); under
   * Weighting::Paper the Hessian is normalised and this is returned all the same, with
   * an arbitrary scale. */
  Matrix6d
  getPoseCovariance() const
  {
    return poseCovariance(final_hessian_);
  }
  /** \brief The 3x3 covariance (m^2, map frame) of the scan origin at the final pose,
   * i.e. of the sensor position o = T_final (0, 0, 0):
   * pointCovariance(getPoseCovariance(), c, o), J = [-[o - c]_x, I]. Same caveats as
   * getPoseCovariance(). */
  Eigen::Matrix3d
  getPositionCovariance() const
  {
    const Eigen::Vector3d origin
        = this->final_transformation_.template topRightCorner<3, 1>()
              .template cast<double>();
    return pointCovariance(getPoseCovariance(), final_hessian_centre_, origin);
  }
  /** \brief One record per iteration of the last align(). */
  const std::vector<IterationRecord>&
  getTrace() const
  {
    return trace_;
  }
  /** \brief The built-in estimator (still used unless setTransformationEstimation()
   * replaced it). */
  typename Estimator::Ptr
  getEstimator() const
  {
    return estimator_;
  }

protected:
  using Base::converged_;
  using Base::convergence_criteria_;
  using Base::corr_dist_threshold_;
  using Base::correspondence_estimation_;
  using Base::correspondence_rejectors_;
  using Base::correspondences_;
  using Base::euclidean_fitness_epsilon_;
  using Base::final_transformation_;
  using Base::input_;
  using Base::max_iterations_;
  using Base::min_number_correspondences_;
  using Base::need_source_blob_;
  using Base::need_target_blob_;
  using Base::nr_iterations_;
  using Base::previous_transformation_;
  using Base::reg_name_;
  using Base::source_has_normals_;
  using Base::target_;
  using Base::target_has_normals_;
  using Base::transformation_;
  using Base::transformation_epsilon_;
  using Base::transformation_estimation_;
  using Base::transformation_rotation_epsilon_;
  using Base::use_reciprocal_correspondence_;
  using pcl::Registration<PointSource, PointTarget, Scalar>::tree_;

  void computeTransformation(PointCloudSource& output, const Matrix4& guess) override;

  /** \brief Computes the target Gaussians if the target changed; false on failure. */
  bool prepareTargetGaussians();
  using Search = BatchSearch<PointTarget>;
  using CorrespondenceEstimator
      = CorrespondenceEstimationOMP<PointSource, PointTarget, Scalar>;
  /** \brief True when the caller handed over the target search method
   * (setSearchMethodTarget with force_no_recompute) and it is built on the target. */
  bool usesCallerTree() const;
  /** \brief RMS of |increment p - p| over cloud[indices] (|t| when empty). */
  static double stepMotion(const PointCloudSource& cloud,
                           const pcl::Indices& indices,
                           const Eigen::Matrix4d& increment);
  /** \brief The one search of the target behind the Gaussians and the correspondences:
   * the caller's (setTargetSearch) while it is built on the target; else the caller's
   * search method (usesCallerTree()), one query at a time; else a BatchKdTree of the
   * target, built once per target. */
  typename Search::ConstPtr targetSearch();
  /** \brief Hands Gaussians, penalties and parameters to the built-in estimator. */
  void configureEstimator();
  /** \brief setRejectBackFaces: drops from `correspondences` those whose target
   * normal faces away from the source's sensor (`source` transformed by
   * final_transformation_); returns how many. */
  std::size_t rejectBackFaces(const PointCloudSource& source,
                              pcl::Correspondences& correspondences) const;
  /** \brief Fails align(): PCL_ERROR, converged_ = false, output = guess applied. */
  void fail(PointCloudSource& output, const Matrix4& guess, const char* why);

  typename Estimator::Ptr estimator_;
  typename CorrespondenceEstimator::Ptr correspondence_omp_;
  typename Search::ConstPtr caller_search_;
  typename BatchKdTree<PointTarget>::ConstPtr batch_tree_;
  PointGaussiansConstPtr target_gaussians_;
  /** \brief The target's k nearest neighbours from its Gaussians (our own exact search
   * only), for the correspondence search's certified queries; null otherwise. */
  NeighbourGraphPtr target_graph_;
  /** \brief Registration's kd-tree of the target (tree_) is built only when something
   * uses it (a replaced correspondence estimator, reciprocal correspondences). */
  bool pcl_tree_stale_ = false;
  /** \brief The transformed source, kept between align() calls. */
  PointCloudSourcePtr input_transformed_;
  Parallelism parallelism_;
  PointGaussiansConstPtr source_gaussians_;
  bool target_gaussians_dirty_ = true;
  bool target_gaussians_supplied_ = false;
  bool source_gaussians_dirty_ = true;
  GaussianEstimationParams gaussian_params_;
  pcl::shared_ptr<Penalties> penalties_;
  CostMode mode_ = CostMode::PointToPlane;
  Weighting weighting_ = Weighting::Paper;
  InformationWeighting information_;
  double scale_ = 0.0;
  double effective_scale_ = 0.0;
  double median_l1_ = 0.0;                  ///< of median_l1_source_
  PointGaussiansConstPtr median_l1_source_; ///< Gaussians median_l1_ belongs to
  RobustKernel kernel_;
  pcl::shared_ptr<const std::vector<float>> source_weights_;
  std::size_t min_target_points_ = 10;
  bool stop_when_objective_rises_ = false;
  bool reject_back_faces_ = false;
  double step_motion_epsilon_ = 0.0;
  Matrix6d final_hessian_ = Matrix6d::Zero();
  Eigen::Vector3d final_hessian_centre_ = Eigen::Vector3d::Zero();
  std::vector<IterationRecord> trace_;
};

#ifndef PCL_PENALTY_ICP_NO_EXTERN_TEMPLATES
extern template class PenaltyIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>;
extern template class PenaltyIterativeClosestPoint<pcl::PointXYZI, pcl::PointXYZI>;
extern template class PenaltyIterativeClosestPoint<pcl::PointNormal, pcl::PointNormal>;
#endif

} // namespace pcl_penalty_icp

#include <pcl_penalty_icp/impl/penalty_icp.hpp>
