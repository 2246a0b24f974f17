#pragma once

#include <pcl/common/centroid.h>

#include <cmath>

namespace pcl_penalty_icp {

template <typename PointT, typename SearchT>
void
computePointGaussians(const pcl::PointCloud<PointT>& cloud,
                      const SearchT& tree,
                      const GaussianEstimationParams& params,
                      PointGaussians& out)
{
  out.assign(cloud.size(), PointGaussian());
  const int k = std::max(params.k_neighbours, 1);
  const double r2 = params.radius > 0.0 ? params.radius * params.radius : 0.0;
  const auto n = static_cast<std::ptrdiff_t>(cloud.size());
#pragma omp parallel
  {
    pcl::Indices nn;
    std::vector<float> d2;
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      const PointT& p = cloud[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        continue;
      const int found = tree.nearestKSearch(p, k, nn, d2);
      if (found <= 0)
        continue;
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
        continue;
      const Eigen::Vector3d mean = sum / used;
      const Eigen::Matrix3d cov = sum2 / used - mean * mean.transpose();
      out[i] = gaussianFromCovariance(cov, params);
    }
  }
}

template <typename PointT>
void
computePointGaussians(const typename pcl::PointCloud<PointT>::ConstPtr& cloud,
                      const GaussianEstimationParams& params,
                      PointGaussians& out)
{
  out.clear();
  if (!cloud || cloud->empty())
    return;
  pcl::KdTreeFLANN<PointT> tree;
  tree.setInputCloud(cloud);
  computePointGaussians(*cloud, tree, params, out);
}

} // namespace pcl_penalty_icp
