#pragma once

#include <pcl/common/io.h>
#include <pcl/console/print.h>

#include <Eigen/Geometry>

#include <cmath>

namespace pcl_penalty_icp {

template <typename PointSource, typename PointTarget, typename Scalar>
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::
    PenaltyIterativeClosestPoint()
: penalties_(pcl::make_shared<Penalties>())
{
  reg_name_ = "PenaltyIterativeClosestPoint";
  estimator_ = pcl::make_shared<Estimator>();
  transformation_estimation_ = estimator_;
  correspondence_omp_ = pcl::make_shared<CorrespondenceEstimator>();
  correspondence_estimation_ = correspondence_omp_;
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::setInputSource(
    const PointCloudSourceConstPtr& cloud)
{
  Base::setInputSource(cloud);
  source_gaussians_dirty_ = true;
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::setInputTarget(
    const PointCloudTargetConstPtr& cloud)
{
  Base::setInputTarget(cloud);
  if (cloud && cloud->empty()) {
    // Registration refuses an empty target and would keep the previous one; keep the
    // empty one instead so that align() fails cleanly and reports the guess.
    target_ = cloud;
    this->target_cloud_updated_ = true;
  }
  // pcl::IterativeClosestPoint inspects PointSource here; the target's own fields
  // count.
  target_has_normals_ = pcl::traits::has_normal_v<PointTarget>;
  target_gaussians_dirty_ = true;
  target_gaussians_supplied_ = false;
  target_gaussians_.reset();
  target_graph_.reset();
  batch_tree_.reset();
  // Registration::initCompute would build its kd-tree of the target here; our own
  // search answers the correspondences, so build it only when used
  // (computeTransformation).
  if (this->target_cloud_updated_ && !this->force_no_recompute_) {
    this->target_cloud_updated_ = false;
    pcl_tree_stale_ = true;
  }
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::setParallelism(
    const Parallelism& parallelism)
{
  parallelism.validate();
  parallelism_ = parallelism;
  correspondence_omp_->setParallelism(parallelism);
  estimator_->setParallelism(parallelism);
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::setTargetSearch(
    const typename Search::ConstPtr& search)
{
  caller_search_ = search;
  if (search)
    this->force_no_recompute_ = true;
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::setTargetGaussians(
    const PointGaussiansConstPtr& gaussians)
{
  target_gaussians_ = gaussians;
  target_gaussians_supplied_ = static_cast<bool>(gaussians);
  target_gaussians_dirty_ = !gaussians;
  target_graph_.reset();
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::
    setGaussianEstimationParams(const GaussianEstimationParams& params)
{
  gaussian_params_ = params;
  if (!target_gaussians_supplied_)
    target_gaussians_dirty_ = true;
  source_gaussians_dirty_ = true;
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::setPenalties(
    const Penalties& penalties)
{
  penalties_ = pcl::make_shared<Penalties>(penalties);
}

template <typename PointSource, typename PointTarget, typename Scalar>
bool
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::prepareTargetGaussians()
{
  if (target_gaussians_supplied_) {
    if (!target_gaussians_ || target_gaussians_->size() != target_->size()) {
      PCL_ERROR("[pcl_penalty_icp::%s::computeTransformation] %zu target Gaussians "
                "given for %zu target points.\n",
                getClassName().c_str(),
                target_gaussians_ ? target_gaussians_->size() : std::size_t(0),
                target_->size());
      return false;
    }
    return true;
  }
  if (!target_gaussians_dirty_ && target_gaussians_
      && target_gaussians_->size() == target_->size())
    return true;
  auto g = pcl::make_shared<PointGaussians>();
  const typename Search::ConstPtr search = targetSearch();
  // Keep the neighbour lists only from our own exact search over the whole target.
  target_graph_.reset();
  if (search == batch_tree_)
    target_graph_ = pcl::make_shared<NeighbourGraph>();
  computePointGaussians(
      *target_, *search, gaussian_params_, *g, parallelism_, target_graph_.get());
  target_gaussians_ = g;
  target_gaussians_dirty_ = false;
  return true;
}

template <typename PointSource, typename PointTarget, typename Scalar>
bool
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::usesCallerTree() const
{
  return this->force_no_recompute_ && tree_ && tree_->getInputCloud() == target_;
}

template <typename PointSource, typename PointTarget, typename Scalar>
typename PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::Search::
    ConstPtr
    PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::targetSearch()
{
  if (caller_search_ && caller_search_->getInputCloud() == target_)
    return caller_search_;
  if (usesCallerTree()) {
    using Wrapped = SearchMethodBatch<PointTarget, pcl::search::KdTree<PointTarget>>;
    return pcl::make_shared<const Wrapped>(tree_, target_);
  }
  if (!batch_tree_ || batch_tree_->getInputCloud() != target_)
    batch_tree_ = pcl::make_shared<const BatchKdTree<PointTarget>>(target_);
  return batch_tree_;
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::configureEstimator()
{
  effective_scale_ = scale_;
  if (!(effective_scale_ > 0.0)) {
    // The median is O(n) over the target: compute it once per set of Gaussians, not
    // per align (the mapper re-aligns against the same cut map many times).
    if (target_gaussians_ != median_l1_source_) {
      median_l1_ = target_gaussians_ ? medianPlaneVariance(*target_gaussians_) : 0.0;
      median_l1_source_ = target_gaussians_;
    }
    effective_scale_ = median_l1_ > 0.0 ? 1.0 / median_l1_ : 1.0 / (0.03 * 0.03);
  }
  if (!estimator_ || transformation_estimation_ != estimator_)
    return; // the caller replaced the estimator: nothing of ours to configure
  estimator_->setCostMode(mode_);
  estimator_->setWeighting(weighting_);
  estimator_->setInformationWeighting(information_);
  estimator_->setScale(effective_scale_);
  estimator_->setRobustKernel(kernel_);
  estimator_->setTargetGaussians(target_gaussians_);
  estimator_->setPenalties(penalties_);
  estimator_->setSourceWeights(source_weights_);
  if (mode_ == CostMode::GaussianToGaussian) {
    if (source_gaussians_dirty_ || !source_gaussians_
        || source_gaussians_->size() != input_->size()) {
      auto g = pcl::make_shared<PointGaussians>();
      computePointGaussians<PointSource>(input_, gaussian_params_, *g, parallelism_);
      source_gaussians_ = g;
      source_gaussians_dirty_ = false;
    }
    estimator_->setSourceGaussians(source_gaussians_);
  } else
    estimator_->setSourceGaussians(nullptr);
}

template <typename PointSource, typename PointTarget, typename Scalar>
std::size_t
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::rejectBackFaces(
    const PointCloudSource& source, pcl::Correspondences& correspondences) const
{
  if (!target_gaussians_)
    return 0;
  // sensor_origin_ is a position whose w PCL leaves at 0: moved as a point.
  const Eigen::Matrix4f T = final_transformation_.template cast<float>();
  const Eigen::Vector3f sensor
      = T.template topLeftCorner<3, 3>() * input_->sensor_origin_.template head<3>()
        + T.template topRightCorner<3, 1>();
  std::size_t kept = 0;
  for (const pcl::Correspondence& c : correspondences) {
    const PointGaussian& g = (*target_gaussians_)[c.index_match];
    const Eigen::Vector3f ray = source[c.index_query].getVector3fMap() - sensor;
    if (!g.valid || !(g.eigenvectors.col(0).dot(ray) > 0.f))
      correspondences[kept++] = c;
  }
  const std::size_t dropped = correspondences.size() - kept;
  correspondences.resize(kept);
  return dropped;
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::fail(
    PointCloudSource& output, const Matrix4& guess, const char* why)
{
  PCL_ERROR(
      "[pcl_penalty_icp::%s::computeTransformation] %s\n", getClassName().c_str(), why);
  convergence_criteria_->setConvergenceState(
      pcl::registration::DefaultConvergenceCriteria<
          Scalar>::CONVERGENCE_CRITERIA_NO_CORRESPONDENCES);
  converged_ = false;
  final_transformation_ = guess;
  output = *input_;
  this->transformCloud(*input_, output, guess);
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::computeTransformation(
    PointCloudSource& output, const Matrix4& guess)
{
  nr_iterations_ = 0;
  converged_ = false;
  trace_.clear();
  final_hessian_.setZero();
  final_transformation_ = guess;
  transformation_ = Matrix4::Identity();

  if (!target_ || target_->size() < min_target_points_)
    return fail(output, guess, "Target cloud is empty or too small.");
  if (!guess.allFinite())
    return fail(output, guess, "Initial guess is not finite.");
  if (!prepareTargetGaussians())
    return fail(output, guess, "Target Gaussians do not match the target.");
  configureEstimator();

  // Non-finite source points are left out of the correspondence search.
  pcl::IndicesPtr finite(new pcl::Indices);
  finite->reserve(input_->size());
  for (std::size_t i = 0; i < input_->size(); ++i) {
    const auto& p = (*input_)[i];
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      finite->push_back(static_cast<pcl::index_t>(i));
  }
  if (finite->size() < min_number_correspondences_)
    return fail(output, guess, "Source cloud has too few finite points.");

  // One buffer for the transformed source, reused between calls; transformCloud
  // copies the other fields, so no separate copy of the input is made.
  if (!input_transformed_ || input_transformed_ == input_)
    input_transformed_.reset(new PointCloudSource);
  const PointCloudSourcePtr input_transformed = input_transformed_;
  if (guess != Matrix4::Identity()) {
    input_transformed->resize(input_->size());
    this->transformCloud(*input_, *input_transformed, guess);
  } else
    *input_transformed = *input_;

  this->determineRequiredBlobData();
  pcl::PCLPointCloud2::Ptr target_blob(new pcl::PCLPointCloud2);
  if (need_target_blob_)
    pcl::toPCLPointCloud2(*target_, *target_blob);

  // Registration's kd-tree of the target, for a replaced estimator or reciprocal
  // correspondences only (setInputTarget deferred it).
  if (pcl_tree_stale_
      && (correspondence_estimation_ != correspondence_omp_
          || use_reciprocal_correspondence_)) {
    tree_->setInputCloud(target_);
    pcl_tree_stale_ = false;
  }
  correspondence_estimation_->setInputTarget(target_);
  // A replaced (PCL) estimator, and reciprocal searches, reuse the target tree
  // Registration::initCompute built (one build per target); ours queries the same
  // search as the target Gaussians.
  if (tree_ && tree_->getInputCloud() == target_)
    correspondence_estimation_->setSearchMethodTarget(tree_, true);
  if (correspondence_estimation_ == correspondence_omp_) {
    correspondence_omp_->setBatchSearch(targetSearch());
    correspondence_omp_->setNeighbourGraph(target_graph_);
  }
  if (correspondence_estimation_->requiresTargetNormals())
    correspondence_estimation_->setTargetNormals(target_blob);
  for (auto& rej : correspondence_rejectors_) {
    if (rej->requiresTargetPoints())
      rej->setTargetPoints(target_blob);
    if (rej->requiresTargetNormals() && target_has_normals_)
      rej->setTargetNormals(target_blob);
  }

  convergence_criteria_->setMaximumIterations(max_iterations_);
  convergence_criteria_->setRelativeMSE(euclidean_fitness_epsilon_);
  convergence_criteria_->setTranslationThreshold(transformation_epsilon_);
  if (transformation_rotation_epsilon_ > 0)
    convergence_criteria_->setRotationThreshold(transformation_rotation_epsilon_);
  else
    convergence_criteria_->setRotationThreshold(1.0 - transformation_epsilon_);

  // 1. correspondences on the transformed source, 2. rejectors, chained
  std::size_t back_faces = 0; // of the last match()
  const auto match = [&] {
    pcl::PCLPointCloud2::Ptr input_transformed_blob;
    if (need_source_blob_) {
      input_transformed_blob.reset(new pcl::PCLPointCloud2);
      pcl::toPCLPointCloud2(*input_transformed, *input_transformed_blob);
    }
    correspondence_estimation_->setInputSource(input_transformed);
    correspondence_estimation_->setIndicesSource(finite);
    if (correspondence_estimation_->requiresSourceNormals())
      correspondence_estimation_->setSourceNormals(input_transformed_blob);
    if (use_reciprocal_correspondence_)
      correspondence_estimation_->determineReciprocalCorrespondences(
          *correspondences_, corr_dist_threshold_);
    else
      correspondence_estimation_->determineCorrespondences(*correspondences_,
                                                           corr_dist_threshold_);
    back_faces = reject_back_faces_
                     ? rejectBackFaces(*input_transformed, *correspondences_)
                     : 0;

    pcl::CorrespondencesPtr temp;
    if (!correspondence_rejectors_.empty())
      temp.reset(new pcl::Correspondences(*correspondences_));
    for (std::size_t i = 0; i < correspondence_rejectors_.size(); ++i) {
      auto& rej = correspondence_rejectors_[i];
      if (rej->requiresSourcePoints())
        rej->setSourcePoints(input_transformed_blob);
      if (rej->requiresSourceNormals() && source_has_normals_)
        rej->setSourceNormals(input_transformed_blob);
      rej->setInputCorrespondences(temp);
      rej->getCorrespondences(*correspondences_);
      if (i < correspondence_rejectors_.size() - 1)
        *temp = *correspondences_;
    }
  };

  using CC = pcl::registration::DefaultConvergenceCriteria<Scalar>;
  double previous_objective = std::numeric_limits<double>::infinity();
  Matrix4 previous_pose = final_transformation_;
  Matrix6d previous_hessian = final_hessian_;
  Eigen::Vector3d previous_centre = final_hessian_centre_;
  // Whether final_hessian_ belongs to final_transformation_ (the stop rule returns
  // the previous pose with its Hessian; a step leaves the Hessian one pose behind).
  bool hessian_at_final_pose = false;
  do {
    previous_transformation_ = transformation_;
    match();

    // 3. minimum count
    if (correspondences_->size() < min_number_correspondences_) {
      PCL_ERROR("[pcl_penalty_icp::%s::computeTransformation] Not enough "
                "correspondences found (%zu < %u). Relax your threshold parameters.\n",
                getClassName().c_str(),
                correspondences_->size(),
                min_number_correspondences_);
      convergence_criteria_->setConvergenceState(
          CC::CONVERGENCE_CRITERIA_NO_CORRESPONDENCES);
      converged_ = false;
      break;
    }

    // 4. estimate on the transformed source (penalties placed with the current pose)
    if (transformation_estimation_ == estimator_)
      estimator_->setCurrentTransformation(
          final_transformation_.template cast<double>());
    transformation_estimation_->estimateRigidTransformation(
        *input_transformed, *target_, *correspondences_, transformation_);

    IterationRecord rec;
    rec.iteration = nr_iterations_;
    rec.correspondences = correspondences_->size();
    rec.back_faces = back_faces;
    if (transformation_estimation_ == estimator_) {
      const EstimateDiagnostics& d = estimator_->getLastDiagnostics();
      rec.cost = d.cost;
      rec.point_cost = d.point_cost;
      rec.penalty_cost = d.penalty_cost;
      rec.objective = d.objective;
      rec.rank = d.rank;
      rec.kernel_scale = d.kernel_scale;
      final_hessian_ = d.hessian;
      final_hessian_centre_ = d.centre;
    }
    const Eigen::Matrix4d inc = transformation_.template cast<double>();
    rec.step_translation = inc.topRightCorner<3, 1>().norm();
    rec.step_rotation
        = Eigen::AngleAxisd(Eigen::Matrix3d(inc.topLeftCorner<3, 3>())).angle();
    rec.step_motion = stepMotion(*input_transformed, *finite, inc);
    trace_.push_back(rec);

    // 4b. the stop rule of the class comment: the last step did not lower the objective
    if (stop_when_objective_rises_ && transformation_estimation_ == estimator_
        && nr_iterations_ > 0 && !(rec.objective < previous_objective)) {
      final_transformation_ = previous_pose; // with its Hessian
      final_hessian_ = previous_hessian;
      final_hessian_centre_ = previous_centre;
      convergence_criteria_->setConvergenceState(CC::CONVERGENCE_CRITERIA_REL_MSE);
      converged_ = true;
      hessian_at_final_pose = true;
      break;
    }
    previous_objective = rec.objective;
    previous_pose = final_transformation_;
    previous_hessian = final_hessian_;
    previous_centre = final_hessian_centre_;

    // 5. compose
    this->transformCloud(*input_transformed, *input_transformed, transformation_);
    final_transformation_ = transformation_ * final_transformation_;
    ++nr_iterations_;

    if (this->update_visualizer_ != nullptr) {
      pcl::Indices src_good, tgt_good;
      for (const auto& c : *correspondences_) {
        src_good.push_back(c.index_query);
        tgt_good.push_back(c.index_match);
      }
      this->update_visualizer_(*input_transformed, src_good, *target_, tgt_good);
    }

    // 6. convergence: the step's effect on the points (setStepMotionEpsilon), then
    // PCL's criteria
    if (step_motion_epsilon_ > 0.0 && rec.step_motion <= step_motion_epsilon_
        && !(transformation_rotation_epsilon_ > 0.0
             && std::cos(rec.step_rotation) < transformation_rotation_epsilon_)) {
      convergence_criteria_->setConvergenceState(CC::CONVERGENCE_CRITERIA_TRANSFORM);
      converged_ = true;
      break;
    }
    converged_ = static_cast<bool>(*convergence_criteria_);
  } while (convergence_criteria_->getConvergenceState()
           == CC::CONVERGENCE_CRITERIA_NOT_CONVERGED);

  // 7. The Hessian at the final pose with the correspondences of that pose (the last
  // estimate's is that of the pose before its step): what getPoseCovariance() needs.
  // Not after a failure (too few correspondences), nor with a replaced estimator.
  if (transformation_estimation_ == estimator_ && !hessian_at_final_pose
      && nr_iterations_ > 0 && final_transformation_.allFinite()
      && convergence_criteria_->getConvergenceState()
             != CC::CONVERGENCE_CRITERIA_NO_CORRESPONDENCES) {
    match();
    estimator_->setCurrentTransformation(final_transformation_.template cast<double>());
    const EstimateDiagnostics& d
        = estimator_->evaluate(*input_transformed, *target_, *correspondences_);
    final_hessian_ = d.hessian;
    final_hessian_centre_ = d.centre;
  }

  if (!final_transformation_.allFinite()) {
    PCL_ERROR("[pcl_penalty_icp::%s::computeTransformation] Diverged to a non-finite "
              "transform; returning the guess.\n",
              getClassName().c_str());
    converged_ = false;
    final_transformation_ = guess;
  }
  output = *input_;
  this->transformCloud(*input_, output, final_transformation_);
}

template <typename PointSource, typename PointTarget, typename Scalar>
double
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::getFitnessScore(
    double max_range)
{
  if (!input_ || !target_ || target_->empty())
    return std::numeric_limits<double>::max();
  PointCloudSource aligned = *input_; // transformCloud writes over a sized cloud
  this->transformCloud(*input_, aligned, final_transformation_);
  std::vector<float> xyz;
  xyz.reserve(3 * aligned.size());
  for (const auto& p : aligned)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      xyz.insert(xyz.end(), {p.x, p.y, p.z});
  const std::size_t n = xyz.size() / 3;
  std::vector<std::size_t> nn(n);
  std::vector<float> d2(n);
  targetSearch()->knnSearch(xyz.data(), n, 1, nn.data(), d2.data());
  double sum = 0.0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < n; ++i)
    // Squared distance against max_range, as pcl::Registration compares them.
    if (nn[i] != Search::npos && d2[i] <= max_range) {
      sum += d2[i];
      ++used;
    }
  return used > 0 ? sum / static_cast<double>(used)
                  : std::numeric_limits<double>::max();
}

template <typename PointSource, typename PointTarget, typename Scalar>
double
PenaltyIterativeClosestPoint<PointSource, PointTarget, Scalar>::stepMotion(
    const PointCloudSource& cloud,
    const pcl::Indices& indices,
    const Eigen::Matrix4d& increment)
{
  // sum |(R - I) p + t|^2 over the points, in double
  const Eigen::Matrix3d A
      = increment.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity();
  const Eigen::Vector3d t = increment.topRightCorner<3, 1>();
  double sum = 0.0;
  for (const pcl::index_t i : indices) {
    const auto& p = cloud[i];
    sum += (A * Eigen::Vector3d(p.x, p.y, p.z) + t).squaredNorm();
  }
  return indices.empty() ? t.norm()
                         : std::sqrt(sum / static_cast<double>(indices.size()));
}

} // namespace pcl_penalty_icp
