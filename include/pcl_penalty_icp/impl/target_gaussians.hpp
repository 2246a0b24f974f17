#pragma once

#include <pcl/common/centroid.h>

#include <pcl_penalty_icp/omp_exception.h>
#include <pcl_penalty_icp/search/search_method_batch.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_penalty_icp {

namespace detail {

/** \brief The Gaussian of `p` from its neighbours (cloud indices `nn`, squared
 * distances `d2`, closest first; `found` of them), or an invalid one. */
template <typename PointT, typename Index>
PointGaussian
gaussianFromNeighbours(const pcl::PointCloud<PointT>& cloud,
                       const PointT& p,
                       const Index* nn,
                       const float* d2,
                       int found,
                       const GaussianEstimationParams& params)
{
  const double r2 = params.radius > 0.0 ? params.radius * params.radius : 0.0;
  // Accumulate in double around the query point (numerically stable).
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum2 = Eigen::Matrix3d::Zero();
  int used = 0;
  const Eigen::Vector3d origin(p.x, p.y, p.z);
  for (int j = 0; j < found; ++j) {
    if (r2 > 0.0 && d2[j] > r2)
      break; // sorted by distance
    const PointT& q = cloud[nn[j]];
    const Eigen::Vector3d d = Eigen::Vector3d(q.x, q.y, q.z) - origin;
    sum += d;
    sum2 += d * d.transpose();
    ++used;
  }
  if (used < params.min_neighbours)
    return PointGaussian();
  const Eigen::Vector3d mean = sum / used;
  const Eigen::Matrix3d cov = sum2 / used - mean * mean.transpose();
  return gaussianFromCovariance(cov, params);
}

template <typename PointT>
bool
isFinitePoint(const PointT& p)
{
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

} // namespace detail

template <typename PointT>
void
computePointGaussians(const pcl::PointCloud<PointT>& cloud,
                      const BatchSearch<PointT>& search,
                      const GaussianEstimationParams& params,
                      PointGaussians& out,
                      const Parallelism& parallelism,
                      NeighbourGraph* graph)
{
  parallelism.validate();
  out.assign(cloud.size(), PointGaussian());
  const int k = std::max(params.k_neighbours, 1);
  const auto n = static_cast<std::ptrdiff_t>(cloud.size());
  if (graph) {
    graph->k = k;
    graph->neighbours.assign(cloud.size() * k, NeighbourGraph::kNone);
    graph->reach.assign(cloud.size(), 0.0f);
  }
  const std::ptrdiff_t block = 128;
  const Eigen::Vector3f viewpoint = cloud.sensor_origin_.template head<3>();
  const bool parallel
      = static_cast<std::size_t>(n) >= parallelism.min_points_for_threads_gaussians;
  OmpExceptionGuard guard;
#pragma omp parallel num_threads(parallelism.ompThreads()) if (parallel)
  {
    std::vector<float> xyz;
    std::vector<std::ptrdiff_t> row;
    std::vector<std::size_t> nn;
    std::vector<float> d2;
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t b = 0; b < n; b += block) {
      guard.run([&] {
        xyz.clear();
        row.clear();
        for (std::ptrdiff_t i = b; i < std::min(n, b + block); ++i) {
          const PointT& p = cloud[i];
          if (!detail::isFinitePoint(p))
            continue;
          xyz.insert(xyz.end(), {p.x, p.y, p.z});
          row.push_back(i);
        }
        nn.resize(row.size() * k);
        d2.resize(row.size() * k);
        search.knnSearch(xyz.data(), row.size(), k, nn.data(), d2.data());
        for (std::size_t r = 0; r < row.size(); ++r) {
          const std::size_t* row_nn = nn.data() + r * k;
          // Neighbours come closest first; those not found are npos, at the end.
          const int found = static_cast<int>(
              std::find(row_nn, row_nn + k, BatchSearch<PointT>::npos) - row_nn);
          if (graph) {
            std::uint32_t* g = graph->neighbours.data() + row[r] * k;
            for (int j = 0; j < found; ++j)
              g[j] = static_cast<std::uint32_t>(row_nn[j]);
            graph->reach[row[r]] = found < k ? std::numeric_limits<float>::infinity()
                                             : std::sqrt(d2[r * k + k - 1]);
          }
          PointGaussian& g = out[row[r]];
          g = detail::gaussianFromNeighbours(
              cloud, cloud[row[r]], row_nn, d2.data() + r * k, found, params);
          orientTowards(g, cloud[row[r]].getVector3fMap(), viewpoint);
        }
      });
    }
  }
  guard.rethrow();
}

template <typename PointT,
          typename SearchT,
          std::enable_if_t<!std::is_base_of_v<BatchSearch<PointT>, SearchT>, int>>
void
computePointGaussians(const pcl::PointCloud<PointT>& cloud,
                      const SearchT& tree,
                      const GaussianEstimationParams& params,
                      PointGaussians& out,
                      const Parallelism& parallelism)
{
  // Not owned: `tree` outlives the call.
  const SearchMethodBatch<PointT, SearchT> search(
      pcl::shared_ptr<const SearchT>(&tree, [](const SearchT*) {}), nullptr);
  computePointGaussians(
      cloud, static_cast<const BatchSearch<PointT>&>(search), params, out, parallelism);
}

template <typename PointT>
void
computePointGaussians(const typename pcl::PointCloud<PointT>::ConstPtr& cloud,
                      const GaussianEstimationParams& params,
                      PointGaussians& out,
                      const Parallelism& parallelism)
{
  out.clear();
  if (!cloud || cloud->empty())
    return;
  const BatchKdTree<PointT> tree(cloud);
  computePointGaussians(*cloud, tree, params, out, parallelism);
}

} // namespace pcl_penalty_icp
