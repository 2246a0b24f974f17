#include <pcl_penalty_icp/mapper/gaussian_refresh.h>

#include <pcl_penalty_icp/omp_exception.h>

#include <pcl/common/centroid.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_penalty_icp {
namespace mapper {

GaussianRefresh::GaussianRefresh(const GaussianEstimationParams& params,
                                 const Parallelism& parallelism)
: params_(params)
, parallelism_(parallelism)
{}

std::vector<std::ptrdiff_t>
GaussianRefresh::select(const std::vector<TargetRef>& refs,
                        const MapArray<Eigen::Vector3f>& xyz,
                        const ChangeCounts& changes,
                        const MapArray<TargetPoint>& targets,
                        std::vector<std::uint32_t>& around) const
{
  const auto n = static_cast<std::ptrdiff_t>(refs.size());
  around.assign(n, 0);
  std::vector<char> redo(n, 0);
  OmpExceptionGuard guard;
  const bool parallel
      = static_cast<std::size_t>(n) >= parallelism_.min_points_for_threads_gaussians;
#pragma omp parallel for schedule(static) if (parallel)                                \
    num_threads(parallelism_.ompThreads())
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    guard.run([&] {
      const TargetPoint& tp = targets[refs[i]];
      if (tp.final())
        return;
      around[i] = changes.around(xyz[tp.point()]);
      redo[i] = tp.computed_count_ == TargetPoint::kNever
                || around[i] > tp.computed_count_ + tp.computed_count_ / 4;
    });
  }
  guard.rethrow();
  std::vector<std::ptrdiff_t> todo;
  for (std::ptrdiff_t i = 0; i < n; ++i)
    if (redo[i])
      todo.push_back(i);
  return todo;
}

void
GaussianRefresh::refresh(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                         const CutMapTree& tree,
                         const std::vector<TargetRef>& refs,
                         const Eigen::Vector3d& centre,
                         double radius,
                         const MapArray<Eigen::Vector3f>& xyz,
                         const ChangeCounts& changes,
                         MapArray<TargetPoint>& targets,
                         PointGaussians& out) const
{
  const double inner = radius - params_.radius;
  const double inner2 = radius > 0.0 && inner > 0.0 ? inner * inner : 0.0;
  out.resize(refs.size());
  const int k = std::max(params_.k_neighbours, 0);
  const float r2
      = params_.radius > 0.0
            ? std::nextafter(static_cast<float>(params_.radius * params_.radius),
                             std::numeric_limits<float>::infinity())
            : std::numeric_limits<float>::infinity();
  const Eigen::Vector3f viewpoint = centre.cast<float>();
  std::vector<std::uint32_t> around;
  const std::vector<std::ptrdiff_t> todo = select(refs, xyz, changes, targets, around);
  // Their k nearest neighbours within the Gaussian radius, a block of queries per
  // FLANN call.
  const CutMapTree::BatchTree::ConstPtr batch = tree.batchTree();
  const auto m = static_cast<std::ptrdiff_t>(todo.size());
  const std::ptrdiff_t block = 128;
  OmpExceptionGuard guard;
  const bool parallel
      = static_cast<std::size_t>(m) >= parallelism_.min_points_for_threads_gaussians;
#pragma omp parallel if (parallel) num_threads(parallelism_.ompThreads())
  {
    std::vector<float> query;
    std::vector<std::size_t> nn;
    std::vector<float> d2;
    pcl::Indices idx;
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t b = 0; b < m; b += block) {
      guard.run([&] {
        const std::ptrdiff_t end = std::min(m, b + block);
        query.clear();
        for (std::ptrdiff_t j = b; j < end; ++j) {
          const pcl::PointXYZ& q = cloud[todo[j]];
          query.insert(query.end(), {q.x, q.y, q.z});
        }
        const auto rows = static_cast<std::size_t>(end - b);
        nn.resize(rows * k);
        d2.resize(rows * k);
        if (batch)
          batch->knnSearch(query.data(), rows, k, nn.data(), d2.data());
        else
          std::fill(d2.begin(), d2.end(), std::numeric_limits<float>::infinity());
        for (std::ptrdiff_t j = b; j < end; ++j) {
          const std::ptrdiff_t i = todo[j];
          const std::size_t* row_nn = nn.data() + (j - b) * k;
          const float* row_d2 = d2.data() + (j - b) * k;
          idx.clear();
          for (int c = 0; c < k && row_d2[c] < r2; ++c) // sorted; npos has +inf
            idx.push_back(static_cast<pcl::index_t>(row_nn[c]));
          const int found = static_cast<int>(idx.size());
          TargetPoint& tp = targets[refs[i]];
          if (found >= params_.min_neighbours) {
            Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
            Eigen::Vector4d mean;
            pcl::computeMeanAndCovarianceMatrix(cloud, idx, cov, mean);
            PointGaussian g = gaussianFromCovariance(cov, params_);
            orientAsBefore(g, tp, xyz[tp.point()], viewpoint);
            tp.setGaussian(g, g.valid && found >= k);
          } else
            tp.setGaussian(PointGaussian(), false);
          const Eigen::Vector3f& p = xyz[tp.point()];
          const bool cut = radius > 0.0
                           && (inner2 == 0.0
                               || (p.cast<double>() - centre).squaredNorm() > inner2);
          tp.computed_count_ = cut ? TargetPoint::kNever : around[i];
        }
      });
    }
  }
  guard.rethrow();
  for (std::size_t i = 0; i < refs.size(); ++i)
    out[i] = targets[refs[i]].gaussian();
}

} // namespace mapper
} // namespace pcl_penalty_icp
