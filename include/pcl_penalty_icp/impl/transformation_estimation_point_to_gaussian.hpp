#pragma once

#include <pcl_penalty_icp/omp_exception.h>

#include <pcl/console/print.h>
#include <pcl/type_traits.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {

template <typename PointSource, typename PointTarget, typename Scalar>
bool
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::
    targetGaussian(const PointCloudTarget& tgt, int i, PointGaussian& g) const
{
  if (i < 0 || static_cast<std::size_t>(i) >= tgt.size())
    return false;
  if (target_gaussians_) {
    if (static_cast<std::size_t>(i) >= target_gaussians_->size())
      return false;
    g = (*target_gaussians_)[i];
    return g.valid;
  }
  if constexpr (pcl::traits::has_normal_v<PointTarget>) {
    // Plane-like Gaussian around the point's normal: l1 = 1/s, l2 = l3 = 1 m^2.
    const auto& pt = tgt[i];
    g = gaussianFromNormal(Eigen::Vector3f(pt.normal_x, pt.normal_y, pt.normal_z),
                           1.0 / scale_,
                           std::max(1.0, 1.0 / scale_));
    return g.valid;
  }
  return false;
}

template <typename PointSource, typename PointTarget, typename Scalar>
std::size_t
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::
    countDistinct(std::size_t block) const
{
  std::size_t n = 0;
  for (const std::size_t used : partial_used_)
    n += used;
  if (n == 0)
    return 0;
  std::size_t size = 16;
  while (size < 2 * n)
    size *= 2;
  const std::size_t mask = size - 1;
  cell_table_.assign(size, 0); // entry: index into cell_keys_ + 1; 0: empty
  const auto home = [mask](const CellKey& c) {
    std::uint64_t h = static_cast<std::uint64_t>(c.x) * 0x9e3779b97f4a7c15ULL;
    h ^= static_cast<std::uint64_t>(c.y) * 0xc2b2ae3d27d4eb4fULL;
    h ^= static_cast<std::uint64_t>(c.z) * 0x165667b19e3779f9ULL;
    h ^= h >> 29;
    return static_cast<std::size_t>(h) & mask;
  };
  std::size_t distinct = 0;
  for (std::size_t b = 0; b < partial_used_.size(); ++b)
    for (std::size_t i = b * block; i < b * block + partial_used_[b]; ++i) {
      const CellKey& c = cell_keys_[i];
      for (std::size_t j = home(c);; j = (j + 1) & mask) {
        if (cell_table_[j] == 0) {
          cell_table_[j] = static_cast<std::uint32_t>(i + 1);
          ++distinct;
          break;
        }
        if (cell_keys_[cell_table_[j] - 1] == c)
          break;
      }
    }
  return distinct;
}

template <typename PointSource, typename PointTarget, typename Scalar>
NormalEquations
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::accumulate(
    const PointCloudSource& src,
    const PointCloudTarget& tgt,
    const std::vector<Pair>& pairs,
    const Eigen::Matrix4d& T_increment,
    EstimateDiagnostics& diag) const
{
  const Eigen::Matrix3d Ri = T_increment.topLeftCorner<3, 3>();
  const Eigen::Vector3d ti = T_increment.topRightCorner<3, 1>();
  const Eigen::Matrix4d T_abs = T_increment * T_map_scan_;
  const Eigen::Matrix3d R_abs = T_abs.topLeftCorner<3, 3>();
  const auto srcPoint = [&](int i) -> Eigen::Vector3d {
    const auto& p = src[i];
    return Ri * Eigen::Vector3d(p.x, p.y, p.z) + ti;
  };

  // Linearisation centre: the mean of the matched (transformed) source points, else
  // of the penalties' scan points (never the map origin, which can lie kilometres
  // away).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::size_t nc = 0;
  for (const Pair& pr : pairs) {
    if (pr.src < 0 || static_cast<std::size_t>(pr.src) >= src.size())
      continue;
    if (weights_ && static_cast<std::size_t>(pr.src) < weights_->size()
        && !((*weights_)[pr.src] > 0.0f))
      continue; // points that do not contribute do not move the centre
    const Eigen::Vector3d p = srcPoint(pr.src);
    if (p.allFinite()) {
      centre += p;
      ++nc;
    }
  }
  if (nc > 0)
    centre /= static_cast<double>(nc);
  else if (penalties_ && !penalties_->empty()) {
    std::size_t np = 0; // direction penalties have no position
    for (const Penalty& pen : *penalties_)
      if (!pen.isDirection()) {
        centre += (T_abs * pen.pointScan().homogeneous()).head<3>();
        ++np;
      }
    if (np > 0)
      centre /= static_cast<double>(np);
  }

  const bool information = weighting_ == Weighting::Information;
  const double range_var = information_.range_sigma * information_.range_sigma;
  // Information: N_eff counts the cells floor(q / L) of the used target points.
  const bool deflate = information && information_.correlation_length > 0.0;
  const double cell_size = information_.correlation_length;
  const double sqrt_s = std::sqrt(scale_);
  // W^-1 of a correspondence in the Gaussian modes (eq. 3; under Information the scan
  // point's range noise added to the target's Gaussian).
  const auto gaussianInformation = [&](const Pair& pr, const PointGaussian& g) {
    const Eigen::Matrix3d N = g.eigenvectors.cast<double>();
    if (mode_ == CostMode::GaussianToGaussian) {
      // W = Sigma_q + R Sigma_p R^T (eq. 3), both positive definite; the same under
      // Information (Sigma_p already carries the scan's noise).
      Eigen::Matrix3d Sp = source_point_variance_ * Eigen::Matrix3d::Identity();
      if (source_gaussians_
          && static_cast<std::size_t>(pr.src) < source_gaussians_->size()
          && (*source_gaussians_)[pr.src].valid)
        Sp = (*source_gaussians_)[pr.src].covariance();
      return Eigen::Matrix3d(
          (g.covariance() + R_abs * Sp * R_abs.transpose()).inverse());
    }
    if (information) // W = Sigma_q + sigma_r^2 I
      return Eigen::Matrix3d(N
                             * (g.eigenvalues.cast<double>().array() + range_var)
                                   .inverse()
                                   .matrix()
                                   .asDiagonal()
                             * N.transpose());
    return Eigen::Matrix3d(N * g.eigenvalues.cast<double>().cwiseInverse().asDiagonal()
                           * N.transpose());
  };
  // Point-to-plane: 1 / variance of the distance to the target's plane. Paper, eq. 7:
  // s. Information: 1 / (l1 + sigma_r^2), the target point's thickness plus the range
  // noise of the scan point.
  const auto planeInformation = [&](const PointGaussian& g) {
    return information ? 1.0 / (static_cast<double>(g.eigenvalues(0)) + range_var)
                       : scale_;
  };
  // RobustKernel::adaptive_scale: the kernel widened by the spread of this estimate's
  // residuals (a first pass over the pairs), never narrowed.
  RobustKernel kernel = kernel_;
  if (kernel.adaptive_scale && kernel.type != RobustKernelType::None) {
    residuals_.clear();
    PointGaussian g;
    for (const Pair& pr : pairs) {
      if (pr.src < 0 || static_cast<std::size_t>(pr.src) >= src.size()
          || !targetGaussian(tgt, pr.tgt, g))
        continue;
      if (weights_ && static_cast<std::size_t>(pr.src) < weights_->size()
          && !((*weights_)[pr.src] > 0.0f))
        continue;
      const auto& qt = tgt[pr.tgt];
      const Eigen::Vector3d e = Eigen::Vector3d(qt.x, qt.y, qt.z) - srcPoint(pr.src);
      const double r
          = mode_ == CostMode::PointToPlane
                ? std::sqrt(planeInformation(g))
                      * std::abs(g.eigenvectors.col(0).template cast<double>().dot(e))
                : std::sqrt(e.dot(gaussianInformation(pr, g) * e));
      if (std::isfinite(r))
        residuals_.push_back(r);
    }
    const double spread
        = robustSpread(residuals_, mode_ == CostMode::PointToPlane ? 1 : 3);
    if (spread > 1.0)
      kernel.scale *= spread;
  }
  diag.kernel_scale = kernel.scale;
  // Fixed blocks merged in order: the sum does not depend on thread scheduling.
  const auto n_pairs = static_cast<std::ptrdiff_t>(pairs.size());
  const std::ptrdiff_t block = 4096;
  const std::ptrdiff_t n_blocks = (n_pairs + block - 1) / block;
  partial_.assign(n_blocks, NormalEquations(centre));
  partial_used_.assign(n_blocks, 0);
  partial_objective_.assign(n_blocks, 0.0);
  if (deflate)
    cell_keys_.resize(pairs.size());
  // A parallel region costs a thread wake-up, which on a loaded machine can take a
  // scheduler time slice (measured ~5 ms per region, 2 cores, load 5): more than the
  // whole sum for a few thousand pairs (~1 ms). Threads only for large sums
  // (Parallelism::min_pairs_for_threads_accumulation).
  const bool parallel
      = pairs.size() >= parallelism_.min_pairs_for_threads_accumulation && n_blocks > 1;
  OmpExceptionGuard guard;
#pragma omp parallel for num_threads(parallelism_.ompThreads())                        \
    schedule(dynamic, 1) if (parallel)
  for (std::ptrdiff_t b = 0; b < n_blocks; ++b) {
    guard.run([&] {
      NormalEquations& local = partial_[b];
      std::size_t& local_used = partial_used_[b];
      double& local_objective = partial_objective_[b];
      PointGaussian g;
      const std::ptrdiff_t end = std::min(n_pairs, (b + 1) * block);
      for (std::ptrdiff_t k = b * block; k < end; ++k) {
        const Pair& pr = pairs[k];
        if (pr.src < 0 || static_cast<std::size_t>(pr.src) >= src.size()
            || !targetGaussian(tgt, pr.tgt, g))
          continue;
        const Eigen::Vector3d p = srcPoint(pr.src);
        const auto& qt = tgt[pr.tgt];
        const Eigen::Vector3d q(qt.x, qt.y, qt.z);
        if (!p.allFinite() || !q.allFinite())
          continue;
        double uw = 1.0;
        if (weights_ && static_cast<std::size_t>(pr.src) < weights_->size())
          uw = (*weights_)[pr.src];
        if (!(uw > 0.0))
          continue;
        const Eigen::Vector3d e = q - p;
        if (mode_ == CostMode::PointToPlane) {
          // Paper, eq. 7: s w (e^T n1)^2. Information: w (e^T n1)^2 / (l1 + sigma_r^2).
          const Eigen::Vector3d n1 = g.eigenvectors.col(0).template cast<double>();
          const double inv_var = planeInformation(g);
          const double sqrt_inv_var = information ? std::sqrt(inv_var) : sqrt_s;
          const double r = sqrt_inv_var * std::abs(n1.dot(e));
          const double w = uw * kernel.weight(r);
          if (local.addTerm(p, q, n1, w * inv_var))
            local_objective += 2.0 * uw * kernel.rho(r);
        } else {
          const Eigen::Matrix3d info = gaussianInformation(pr, g); // W^-1
          // eq. 3: e^T W^-1 e = sum_i (e^T n_i)^2 / l_i, the three rows at once.
          const double m2 = e.dot(info * e);
          if (!(m2 >= 0.0))
            continue; // non-finite (singular W)
          const double w = uw * kernel.weight(std::sqrt(m2));
          if (!local.addInformationTerm(p, q, w * info))
            continue;
          local_objective += 2.0 * uw * kernel.rho(std::sqrt(m2));
        }
        if (deflate) {
          // Cells of the target point: independent of the pose, so N_eff does not
          // change with the increment for given correspondences.
          const auto cell = [&](double v) {
            return static_cast<std::int64_t>(
                std::clamp(std::floor(v / cell_size), -9.0e18, 9.0e18));
          };
          cell_keys_[b * block + local_used] = {cell(q.x()), cell(q.y()), cell(q.z())};
        }
        ++local_used;
      }
    });
  }
  guard.rethrow();
  NormalEquations points(centre);
  std::size_t used = 0;
  double objective = 0.0;
  for (std::ptrdiff_t b = 0; b < n_blocks; ++b) {
    points.merge(partial_[b]);
    used += partial_used_[b];
    objective += partial_objective_[b];
  }

  std::size_t effective = used;
  if (deflate) // a hash set: the count does not depend on the order (deterministic)
    effective = countDistinct(static_cast<std::size_t>(block));
  if (information) {
    // (N_eff / M) sum over points (no 1/M: each correspondence weighs with its own
    // variance, deflated for the correlation of neighbouring correspondences).
    const double f
        = used > 0 ? static_cast<double>(effective) / static_cast<double>(used) : 0.0;
    if (effective != used)
      points.scale(f);
    diag.objective = f * objective;
    // The floor of InformationWeighting::registration_sigma: errors every
    // correspondence shares (the map's blur, residual motion distortion) bound the
    // precision of the whole registration. The point term is scaled so that its best
    // constrained translation has at most 1 / sigma_reg^2; the ratios between
    // directions (the degenerate ones) stay.
    const double sr = information_.registration_sigma;
    if (sr > 0.0 && used > 0) {
      const Eigen::Matrix3d Htt = points.hessian().template bottomRightCorner<3, 3>();
      const double top
          = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Htt, Eigen::EigenvaluesOnly)
                .eigenvalues()
                .maxCoeff();
      const double cap = 1.0 / (sr * sr);
      if (top > cap) {
        points.scale(cap / top);
        diag.objective *= cap / top;
      }
    }
  } else {
    // eq. 4: (1/M) sum over points + (1/K) sum over penalties.
    if (used > 0)
      points.scale(1.0 / static_cast<double>(used));
    diag.objective = used > 0 ? objective / static_cast<double>(used) : 0.0;
  }
  diag.point_cost = points.cost();
  diag.correspondences = used;
  diag.effective_correspondences = effective;

  NormalEquations pens(centre);
  std::size_t K = 0;
  if (penalties_) {
    for (const Penalty& pen : *penalties_) {
      const Eigen::Vector3d& q = pen.pointMap();
      if (pen.isDirection()) {
        const Eigen::Vector3d d = R_abs * pen.pointScan();
        for (int i = 0; i < 3; ++i)
          pens.addDirectionTerm(
              d, q, pen.eigenvectors().col(i), 1.0 / pen.eigenvalues()(i));
      } else {
        const Eigen::Vector3d p = (T_abs * pen.pointScan().homogeneous()).head<3>();
        for (int i = 0; i < 3; ++i)
          pens.addTerm(p, q, pen.eigenvectors().col(i), 1.0 / pen.eigenvalues()(i));
      }
      ++K;
    }
  }
  // Paper: (1/K) sum (eq. 4). Information: summed, each penalty an independent
  // measurement with its own covariance.
  if (K > 0 && !information)
    pens.scale(1.0 / static_cast<double>(K));
  diag.penalty_cost = pens.cost();
  diag.objective += diag.penalty_cost;
  diag.penalties = K;

  points.merge(pens);
  diag.cost = points.cost();
  diag.centre = centre;
  diag.hessian = points.hessian();
  return points;
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::estimate(
    const PointCloudSource& src,
    const PointCloudTarget& tgt,
    const std::vector<Pair>& pairs,
    Matrix4& transformation_matrix) const
{
  EstimateDiagnostics diag;
  const NormalEquations ne
      = accumulate(src, tgt, pairs, Eigen::Matrix4d::Identity(), diag);
  const Vector6d x = ne.solve(degeneracy_threshold_, &diag.rank);
  last_ = diag;
  transformation_matrix
      = NormalEquations::incrementToTransform(x, ne.centre()).template cast<Scalar>();
}

template <typename PointSource, typename PointTarget, typename Scalar>
template <typename SrcIndex, typename TgtIndex>
bool
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::makePairs(
    std::size_t n_src,
    std::size_t n_tgt,
    SrcIndex src_of,
    TgtIndex tgt_of,
    std::vector<Pair>& pairs)
{
  if (n_src != n_tgt) {
    PCL_ERROR("[pcl_penalty_icp::TransformationEstimationPointToGaussian::"
              "estimateRigidTransformation] %zu source entries but %zu target "
              "entries!\n",
              n_src,
              n_tgt);
    return false;
  }
  pairs.resize(n_src);
  for (std::size_t i = 0; i < n_src; ++i)
    pairs[i] = {static_cast<int>(src_of(i)), static_cast<int>(tgt_of(i))};
  return true;
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::makePairs(
    const pcl::Correspondences& correspondences, std::vector<Pair>& pairs)
{
  pairs.clear();
  pairs.reserve(correspondences.size());
  for (const auto& c : correspondences)
    if (c.index_query >= 0 && c.index_match >= 0)
      pairs.push_back(
          {static_cast<int>(c.index_query), static_cast<int>(c.index_match)});
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::
    estimateRigidTransformation(const PointCloudSource& cloud_src,
                                const PointCloudTarget& cloud_tgt,
                                Matrix4& transformation_matrix) const
{
  std::vector<Pair>& pairs = pairs_;
  const auto same = [](std::size_t i) { return i; };
  transformation_matrix.setIdentity();
  if (makePairs(cloud_src.size(), cloud_tgt.size(), same, same, pairs))
    estimate(cloud_src, cloud_tgt, pairs, transformation_matrix);
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::
    estimateRigidTransformation(const PointCloudSource& cloud_src,
                                const pcl::Indices& indices_src,
                                const PointCloudTarget& cloud_tgt,
                                Matrix4& transformation_matrix) const
{
  std::vector<Pair>& pairs = pairs_;
  const auto src = [&](std::size_t i) { return indices_src[i]; };
  const auto same = [](std::size_t i) { return i; };
  transformation_matrix.setIdentity();
  if (makePairs(indices_src.size(), cloud_tgt.size(), src, same, pairs))
    estimate(cloud_src, cloud_tgt, pairs, transformation_matrix);
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::
    estimateRigidTransformation(const PointCloudSource& cloud_src,
                                const pcl::Indices& indices_src,
                                const PointCloudTarget& cloud_tgt,
                                const pcl::Indices& indices_tgt,
                                Matrix4& transformation_matrix) const
{
  std::vector<Pair>& pairs = pairs_;
  const auto src = [&](std::size_t i) { return indices_src[i]; };
  const auto tgt = [&](std::size_t i) { return indices_tgt[i]; };
  transformation_matrix.setIdentity();
  if (makePairs(indices_src.size(), indices_tgt.size(), src, tgt, pairs))
    estimate(cloud_src, cloud_tgt, pairs, transformation_matrix);
}

template <typename PointSource, typename PointTarget, typename Scalar>
void
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::
    estimateRigidTransformation(const PointCloudSource& cloud_src,
                                const PointCloudTarget& cloud_tgt,
                                const pcl::Correspondences& correspondences,
                                Matrix4& transformation_matrix) const
{
  makePairs(correspondences, pairs_);
  estimate(cloud_src, cloud_tgt, pairs_, transformation_matrix);
}

template <typename PointSource, typename PointTarget, typename Scalar>
const EstimateDiagnostics&
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::evaluate(
    const PointCloudSource& cloud_src,
    const PointCloudTarget& cloud_tgt,
    const pcl::Correspondences& correspondences) const
{
  makePairs(correspondences, pairs_);
  EstimateDiagnostics diag;
  const NormalEquations ne
      = accumulate(cloud_src, cloud_tgt, pairs_, Eigen::Matrix4d::Identity(), diag);
  ne.solve(degeneracy_threshold_, &diag.rank);
  last_ = diag;
  return last_;
}

template <typename PointSource, typename PointTarget, typename Scalar>
double
TransformationEstimationPointToGaussian<PointSource, PointTarget, Scalar>::computeCost(
    const PointCloudSource& cloud_src,
    const PointCloudTarget& cloud_tgt,
    const pcl::Correspondences& correspondences,
    const Eigen::Matrix4d& T_increment) const
{
  EstimateDiagnostics diag;
  std::vector<Pair> pairs;
  makePairs(correspondences, pairs);
  return accumulate(cloud_src, cloud_tgt, pairs, T_increment, diag).cost();
}

} // namespace pcl_penalty_icp
