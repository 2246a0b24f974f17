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
#include <pcl_penalty_icp/weighting.h>

#include <pcl/registration/transformation_estimation.h>

#include <cstdint>

namespace pcl_penalty_icp {

/** \brief Per-step diagnostics of the estimator (the last call).
 *
 * The Hessian H = sum w J^T J of the accumulated terms, parametrised as in
 * NormalEquations: [rotation (rad) about `centre`; translation (m)]. Under
 * Weighting::Information it is the Gauss-Newton information matrix of the pose (units
 * m^-2, rad^-2 and m^-1 rad^-1 off the diagonal blocks), so its inverse is a pose
 * covariance; under Weighting::Paper it is normalised (the 1/M and 1/K of eq. 4) and
 * its scale is arbitrary. The costs are those of the weighting in use. */
struct EstimateDiagnostics
{
  Matrix6d hessian = Matrix6d::Zero();              ///< H, see above
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(); ///< linearisation centre c
  /** \brief J before the step: eq. 4 / eq. 7 (Paper) or the Information cost. */
  double cost = 0.0;
  /** \brief The point term: (1/M) sum (Paper), (N_eff/M) sum (Information). */
  double point_cost = 0.0;
  /** \brief The penalty term: (1/K) sum (Paper), sum (Information). */
  double penalty_cost = 0.0;
  /** \brief The robust objective before the step: the point term with the kernel's
   * 2 rho(r_m) in place of the squared residuals ((1/M) sum 2 rho(r_m) under Paper,
   * (N_eff/M) sum 2 rho(r_m) under Information; = point_cost without a kernel) +
   * penalty_cost. Unlike `cost` (IRLS-weighted squares) it is the function the
   * iterations minimise, so its change from one iteration to the next is comparable
   * (PenaltyIterativeClosestPoint's stop rule). */
  double objective = 0.0;
  std::size_t correspondences = 0; ///< M actually used
  /** \brief N_eff: under Weighting::Information with a correlation length > 0, the
   * number of distinct cells of the used correspondences' target points; otherwise
   * (no deflation, or Weighting::Paper) = correspondences. */
  std::size_t effective_correspondences = 0;
  std::size_t penalties = 0; ///< K
  /// The robust kernel's scale in this estimate (RobustKernel::adaptive_scale widens
  /// it while the residuals' spread exceeds their model).
  double kernel_scale = 0.0;
  int rank = 0; ///< constrained directions of the step
};

/** \brief TransformationEstimation for the point-to-Gaussian cost with penalties.
 *
 * Under Weighting::Paper (the default) it minimises (eq. 4 / eq. 7)
 * \f[ J = \frac{1}{M}\sum_m w_m\, c_m(e_m) + \frac{1}{K}\sum_k e_k^T W_k^{-1} e_k \f]
 * where c_m = s (e^T n_1)^2 (PointToPlane), e^T W^-1 e with the target Gaussian
 * (PointToGaussian) or with W = Sigma_q + R Sigma_p R^T (GaussianToGaussian).
 *
 * Under Weighting::Information every term carries its own variance and the sums are
 * not normalised (issue #13): in PointToPlane mode
 * \f[ J = \frac{N_{eff}}{M}\sum_m w_m
 *         \frac{(e_m^T n_{1,m})^2}{l_{1,m} + \sigma_r^2}
 *         + \sum_k e_k^T W_k^{-1} e_k \f]
 * with l_1 the target Gaussian's smallest eigenvalue (the plane-thickness variance;
 * 1/s for a Gaussian from the target's normal) and sigma_r the scan's range noise
 * (InformationWeighting::range_sigma); the robust kernel sees
 * r = |e^T n_1| / sqrt(l_1 + sigma_r^2). PointToGaussian uses
 * W = Sigma_q + sigma_r^2 I, GaussianToGaussian W = Sigma_q + R Sigma_p R^T unchanged
 * (the source Gaussian already carries the scan's noise). N_eff / M deflates the point
 * term for the correlation of neighbouring correspondences: N_eff is the number of
 * distinct cells floor(q / L) (L = InformationWeighting::correlation_length) holding
 * the target points q of the M correspondences used (N_eff = M for L <= 0). The
 * Gauss-Newton Hessian is then the information matrix of the pose.
 *
 * Every term is decomposed into point-to-plane rows (eq. 3) and accumulated, in
 * double, into one NormalEquations. Each call performs one linearised step (like PCL's
 * TransformationEstimationPointToPlaneLLS); the ICP loop iterates.
 *
 * The estimator only sees the transformed source. Side data is passed through setters
 * the ICP calls each iteration: target Gaussians (indexed by target index), source
 * Gaussians for GaussianToGaussian (indexed by source index, in the original source
 * frame), optional per-source-point weights, the penalties and the current absolute
 * transform T_map_scan (which maps the original source onto the transformed one).
 *
 * Terms are summed over fixed blocks of pairs merged in block order, and N_eff is
 * counted from per-block sorted cell keys merged at the end, so the result is the same
 * for any thread count (setParallelism).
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

  /** \brief Accumulates the terms at the current (transformed) source and penalties,
   * for the given correspondences, without taking a step: the Hessian, costs and rank
   * of the current pose (also kept as getLastDiagnostics()). */
  const EstimateDiagnostics&
  evaluate(const PointCloudSource& cloud_src,
           const PointCloudTarget& cloud_tgt,
           const pcl::Correspondences& correspondences) const;

  /** \brief The cost J (of the weighting in use) after applying the increment
   * `T_increment` to the (transformed) source and to the penalties, for the same
   * correspondences, without taking a step (for Jacobian checks and tests). */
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
  /** \brief Weighting::Paper (default: eq. 4 / eq. 7) or Weighting::Information. */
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
  /** \brief s of eq. 7 (m^-2), the inverse variance of a point's distance to its
   * plane. Default 1/0.03^2. Used in PointToPlane mode under Weighting::Paper, and as
   * l_1 = 1/s of the Gaussians made from target normals. */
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

  /** \brief Key of a cell of size InformationWeighting::correlation_length. */
  struct CellKey
  {
    std::int64_t x, y, z;
    bool
    operator==(const CellKey& o) const
    {
      return x == o.x && y == o.y && z == o.z;
    }
  };

  /** \brief The number of distinct cells among the used keys of every block
   * (cell_keys_[b * block, b * block + partial_used_[b])), in a hash set. */
  std::size_t countDistinct(std::size_t block) const;

  /** \brief Builds the normal equations of the weighting in use for the given pairs. */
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
  Weighting weighting_ = Weighting::Paper;
  InformationWeighting information_;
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
  mutable std::vector<double> residuals_; ///< RobustKernel::adaptive_scale's pass
  /// Cell keys of the used correspondences (Information with deflation): block b
  /// writes partial_used_[b] keys from b * block on (countDistinct counts them).
  mutable std::vector<CellKey> cell_keys_;
  mutable std::vector<std::uint32_t> cell_table_; ///< countDistinct's hash set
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
