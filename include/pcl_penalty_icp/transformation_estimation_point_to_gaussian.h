/**
 * \file transformation_estimation_point_to_gaussian.h
 * \brief One Gauss-Newton step of the point-to-Gaussian cost with penalties
 *        (Babin et al., FSR 2019, eq. 3, 4 and 7).
 */
#pragma once

#include <pcl_penalty_icp/cost_mode.h>
#include <pcl_penalty_icp/normal_equations.h>
#include <pcl_penalty_icp/parallelism.h>
#include <pcl_penalty_icp/penalty.h>
#include <pcl_penalty_icp/robust_kernel.h>
#include <pcl_penalty_icp/target_gaussians.h>

#include <pcl/registration/transformation_estimation.h>

namespace pcl_penalty_icp {

/** \brief Per-step diagnostics of the estimator (the last call). */
struct EstimateDiagnostics
{
  Matrix6d hessian
      = Matrix6d::Zero(); ///< normalised, parametrisation of NormalEquations
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(); ///< linearisation centre c
  double cost = 0.0;         ///< J of eq. 4 / eq. 7 before the step
  double point_cost = 0.0;   ///< (1/M) part
  double penalty_cost = 0.0; ///< (1/K) part
  /** \brief The robust objective before the step: (1/M) sum 2 rho(r_m) (the kernel's
   * cost, = point_cost without a kernel) + penalty_cost. Unlike `cost` (IRLS-weighted
   * squares) it is the function the iterations minimise, so its change from one
   * iteration to the next is comparable (PenaltyIterativeClosestPoint's stop rule). */
  double objective = 0.0;
  std::size_t correspondences = 0; ///< M actually used
  std::size_t penalties = 0;       ///< K
  int rank = 0;                    ///< constrained directions of the step
};

/** \brief TransformationEstimation for the point-to-Gaussian cost with penalties.
 *
 * Minimises (eq. 4 / eq. 7)
 * \f[ J = \frac{1}{M}\sum_m w_m\, c_m(e_m) + \frac{1}{K}\sum_k e_k^T W_k^{-1} e_k \f]
 * where c_m = s (e^T n_1)^2 (PointToPlane), e^T W^-1 e with the target Gaussian
 * (PointToGaussian) or with W = Sigma_q + R Sigma_p R^T (GaussianToGaussian); every
 * term is decomposed into point-to-plane rows (eq. 3) and accumulated, in double, into
 * one NormalEquations. Each call performs one linearised step (like PCL's
 * TransformationEstimationPointToPlaneLLS); the ICP loop iterates.
 *
 * The estimator only sees the transformed source. Side data is passed through setters
 * the ICP calls each iteration: target Gaussians (indexed by target index), source
 * Gaussians for GaussianToGaussian (indexed by source index, in the original source
 * frame), optional per-source-point weights, the penalties and the current absolute
 * transform T_map_scan (which maps the original source onto the transformed one).
 *
 * Terms are summed over fixed blocks of pairs merged in block order, so the result is
 * the same for any thread count (setParallelism).
 *
 * Without target Gaussians, PointToPlane mode uses the target's normal_x/y/z fields
 * when PointTarget has them. Correspondences whose Gaussian is invalid, or with
 * non-finite data, are skipped.
 *
 * \code
 * auto est = pcl::make_shared<TransformationEstimationPointToGaussian<P, P>>();
 * est->setTargetGaussians(gaussians);
 * est->setPenalties(penalties);
 * icp.setTransformationEstimation(est);   // any pcl::Registration
 * \endcode
 */
template <typename PointSource, typename PointTarget, typename Scalar = float>
class TransformationEstimationPointToGaussian
: public pcl::registration::TransformationEstimation<PointSource, PointTarget, Scalar>
{
public:
  using Ptr = pcl::shared_ptr<
      TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>>;
  using ConstPtr = pcl::shared_ptr<
      const TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>>;
  using Base
      = pcl::registration::TransformationEstimation<PointSource, PointTarget, Scalar>;
  using Matrix4 = typename Base::Matrix4;
  using PointCloudSource = pcl::PointCloud<PointSource>;
  using PointCloudTarget = pcl::PointCloud<PointTarget>;
  using WeightsConstPtr = pcl::shared_ptr<const std::vector<float>>;
  using PenaltiesConstPtr = pcl::shared_ptr<const Penalties>;

  TransformationEstimationPointToGaussian() = default;
  ~TransformationEstimationPointToGaussian() override = default;

  /** \brief Correspondences src[i] <-> tgt[i]. */
  void estimateRigidTransformation(const PointCloudSource& cloud_src,
                                   const PointCloudTarget& cloud_tgt,
                                   Matrix4& transformation_matrix) const override;
  /** \brief Correspondences src[indices_src[i]] <-> tgt[i]. */
  void estimateRigidTransformation(const PointCloudSource& cloud_src,
                                   const pcl::Indices& indices_src,
                                   const PointCloudTarget& cloud_tgt,
                                   Matrix4& transformation_matrix) const override;
  /** \brief Correspondences src[indices_src[i]] <-> tgt[indices_tgt[i]]. */
  void estimateRigidTransformation(const PointCloudSource& cloud_src,
                                   const pcl::Indices& indices_src,
                                   const PointCloudTarget& cloud_tgt,
                                   const pcl::Indices& indices_tgt,
                                   Matrix4& transformation_matrix) const override;
  /** \brief Correspondences given as pcl::Correspondences. */
  void estimateRigidTransformation(const PointCloudSource& cloud_src,
                                   const PointCloudTarget& cloud_tgt,
                                   const pcl::Correspondences& correspondences,
                                   Matrix4& transformation_matrix) const override;

  /** \brief The cost J of eq. 4 / eq. 7 after applying the increment `T_increment` to
   * the (transformed) source and to the penalties, for the same correspondences,
   * without taking a step (for Jacobian checks and tests). */
  double computeCost(const PointCloudSource& cloud_src,
                     const PointCloudTarget& cloud_tgt,
                     const pcl::Correspondences& correspondences,
                     const Eigen::Matrix4d& T_increment
                     = Eigen::Matrix4d::Identity()) const;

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
  /** \brief s of eq. 7 (m^-2), the inverse variance of a point's distance to its
   * plane. Default 1/0.03^2. Used in PointToPlane mode only. */
  void
  setScale(double s)
  {
    scale_ = s;
  }
  double
  getScale() const
  {
    return scale_;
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
  void
  setTargetGaussians(const PointGaussiansConstPtr& g)
  {
    target_gaussians_ = g;
  }
  void
  setSourceGaussians(const PointGaussiansConstPtr& g)
  {
    source_gaussians_ = g;
  }
  /** \brief Isotropic scan-point variance (m^2) for GaussianToGaussian when no source
   * Gaussians are given. */
  void
  setSourcePointVariance(double v)
  {
    source_point_variance_ = v;
  }
  /** \brief Per-source-point weights (indexed by source index), multiplied into w. */
  void
  setSourceWeights(const WeightsConstPtr& w)
  {
    weights_ = w;
  }
  void
  setPenalties(const PenaltiesConstPtr& p)
  {
    penalties_ = p;
  }
  /** \brief The current absolute transform (original source -> transformed source);
   * needed to place the penalties' scan points and to rotate source covariances. */
  void
  setCurrentTransformation(const Eigen::Matrix4d& T_map_scan)
  {
    T_map_scan_ = T_map_scan;
  }
  /** \brief Threshold of the degeneracy-aware solve (NormalEquations::solve). */
  void
  setDegeneracyThreshold(double t)
  {
    degeneracy_threshold_ = t;
  }

  /** \brief Thread count and minimum job size (min_pairs_for_threads_accumulation);
   * throws std::invalid_argument for invalid values (Parallelism::validate). */
  void
  setParallelism(const Parallelism& parallelism)
  {
    parallelism.validate();
    parallelism_ = parallelism;
  }
  const Parallelism&
  getParallelism() const
  {
    return parallelism_;
  }

  /** \brief Diagnostics of the last estimateRigidTransformation call. */
  const EstimateDiagnostics&
  getLastDiagnostics() const
  {
    return last_;
  }

protected:
  /** \brief One correspondence pair (index into source, index into target). */
  struct Pair
  {
    int src;
    int tgt;
  };

  /** \brief Pairs (src_of(i), tgt_of(i)) for i < n_src; PCL_ERROR and false when
   * the two counts differ. */
  template <typename SrcIndex, typename TgtIndex>
  static bool makePairs(std::size_t n_src,
                        std::size_t n_tgt,
                        SrcIndex src_of,
                        TgtIndex tgt_of,
                        std::vector<Pair>& pairs);
  /** \brief Pairs of the valid correspondences, into `pairs`. */
  static void makePairs(const pcl::Correspondences& correspondences,
                        std::vector<Pair>& pairs);

  /** \brief Builds the normalised normal equations for the given pairs. */
  NormalEquations accumulate(const PointCloudSource& src,
                             const PointCloudTarget& tgt,
                             const std::vector<Pair>& pairs,
                             const Eigen::Matrix4d& T_increment,
                             EstimateDiagnostics& diag) const;

  /** \brief accumulate + solve + diagnostics, writing the increment. */
  void estimate(const PointCloudSource& src,
                const PointCloudTarget& tgt,
                const std::vector<Pair>& pairs,
                Matrix4& transformation_matrix) const;

  /** \brief The target Gaussian of one target point; false if none or invalid. */
  bool targetGaussian(const PointCloudTarget& tgt, int i, PointGaussian& g) const;

  CostMode mode_ = CostMode::PointToPlane;
  double scale_ = 1.0 / (0.03 * 0.03);
  RobustKernel kernel_;
  PointGaussiansConstPtr target_gaussians_;
  PointGaussiansConstPtr source_gaussians_;
  double source_point_variance_ = 0.02 * 0.02;
  WeightsConstPtr weights_;
  PenaltiesConstPtr penalties_;
  Eigen::Matrix4d T_map_scan_ = Eigen::Matrix4d::Identity();
  double degeneracy_threshold_ = 1e-9;
  Parallelism parallelism_;
  mutable EstimateDiagnostics last_;
  // Buffers reused from call to call (no allocation per ICP iteration once sized); they
  // make concurrent calls on one estimator unsafe, as last_ already does.
  mutable std::vector<Pair> pairs_;
  mutable std::vector<NormalEquations> partial_;
  mutable std::vector<std::size_t> partial_used_;
  mutable std::vector<double> partial_objective_;
};

#ifndef PCL_PENALTY_ICP_NO_EXTERN_TEMPLATES
extern template class TransformationEstimationPointToGaussian<pcl::PointXYZ,
                                                              pcl::PointXYZ>;
extern template class TransformationEstimationPointToGaussian<pcl::PointXYZI,
                                                              pcl::PointXYZI>;
extern template class TransformationEstimationPointToGaussian<pcl::PointNormal,
                                                              pcl::PointNormal>;
#endif

} // namespace pcl_penalty_icp

#include <pcl_penalty_icp/impl/transformation_estimation_point_to_gaussian.hpp>
