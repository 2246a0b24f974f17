// Small trajectory and map metrics for the mapper tests (kept local so that the
// tests do not depend on the eval library, which judges outputs independently).
#pragma once

#include <pcl_penalty_icp/io/trajectory_io.h>

#include <pcl/common/centroid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <map>
#include <random>
#include <vector>

namespace ppi_test {

using pcl_penalty_icp::io::StampedPose;

/// Ground-truth pose per estimated pose, matched by stamp (1 ms).
inline std::vector<std::pair<Eigen::Isometry3d, Eigen::Isometry3d>>
matchByStamp(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt)
{
  std::map<long long, Eigen::Isometry3d> g;
  for (const auto& p : gt)
    g[std::llround(p.stamp * 1000.0)] = p.pose;
  std::vector<std::pair<Eigen::Isometry3d, Eigen::Isometry3d>> out;
  for (const auto& p : est) {
    const auto it = g.find(std::llround(p.stamp * 1000.0));
    if (it != g.end())
      out.emplace_back(p.pose, it->second);
  }
  return out;
}

/// RMS position error, no alignment (both in the ENU map frame).
inline double
ateRms(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt)
{
  const auto m = matchByStamp(est, gt);
  double s = 0;
  for (const auto& [e, g] : m)
    s += (e.translation() - g.translation()).squaredNorm();
  return m.empty() ? NAN : std::sqrt(s / m.size());
}

/// Start-to-end gap: error of the estimated first-to-last displacement.
inline double
loopGap(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt)
{
  const auto m = matchByStamp(est, gt);
  if (m.size() < 2)
    return NAN;
  const Eigen::Vector3d de
      = m.back().first.translation() - m.front().first.translation();
  const Eigen::Vector3d dg
      = m.back().second.translation() - m.front().second.translation();
  return (de - dg).norm();
}

/// Pitch (rad) of the scan frame's forward direction in the map frame, as seen by
/// the body: uses the difference rotation's angle about the body's lateral axis.
inline double
pitchError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt)
{
  // Error rotation in the ground-truth frame; its y component is the pitch error
  // for small angles (the scan y axis is the platform's lateral axis).
  const Eigen::AngleAxisd aa(gt.linear().transpose() * est.linear());
  return (aa.angle() * aa.axis()).y();
}

/// Mean plane thickness: sqrt of the smallest covariance eigenvalue of the
/// neighbourhood (radius) of `samples` random points, averaged (m). Lower is crisper.
inline double
meanPlaneThickness(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                   double radius,
                   std::size_t samples = 3000,
                   unsigned seed = 7)
{
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, cloud->size() - 1);
  double sum = 0;
  std::size_t n = 0;
  pcl::Indices idx;
  std::vector<float> d2;
  for (std::size_t s = 0; s < samples; ++s) {
    if (tree.radiusSearch((*cloud)[pick(rng)], radius, idx, d2) < 10)
      continue;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    Eigen::Vector4d mean;
    pcl::computeMeanAndCovarianceMatrix(*cloud, idx, cov, mean);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    sum += std::sqrt(std::max(0.0, es.eigenvalues()(0)));
    ++n;
  }
  return n ? sum / n : NAN;
}

} // namespace ppi_test
