// Analytic test surfaces with known geometry, shared by the core tests.
#pragma once

#include <pcl/common/transforms.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace ppi_test {

/** Sets x, y, z (and a true normal when the type has one). */
template <typename PointT>
PointT
makePoint(const Eigen::Vector3d& p, const Eigen::Vector3d& n)
{
  PointT pt;
  pt.x = static_cast<float>(p.x());
  pt.y = static_cast<float>(p.y());
  pt.z = static_cast<float>(p.z());
  if constexpr (pcl::traits::has_normal_v<PointT>) {
    pt.normal_x = static_cast<float>(n.x());
    pt.normal_y = static_cast<float>(n.y());
    pt.normal_z = static_cast<float>(n.z());
  }
  return pt;
}

/** A well-constrained outdoor-like scene around the origin: wavy terrain
 * z = 0.5 sin(x/3) cos(y/4), three vertical trunks (cylinders) and a box wall. Points
 * carry Gaussian noise `sigma` along their normal. */
template <typename PointT>
typename pcl::PointCloud<PointT>::Ptr
makeScene(double sigma, unsigned seed, double step = 0.25)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto cloud = pcl::make_shared<pcl::PointCloud<PointT>>();
  auto add = [&](const Eigen::Vector3d& p, Eigen::Vector3d n) {
    n.normalize();
    cloud->push_back(makePoint<PointT>(p + sigma * noise(rng) * n, n));
  };
  for (double x = -10; x <= 10; x += step)
    for (double y = -10; y <= 10; y += step) {
      const double z = 0.5 * std::sin(x / 3) * std::cos(y / 4);
      const Eigen::Vector3d n(-0.5 / 3 * std::cos(x / 3) * std::cos(y / 4),
                              0.5 / 4 * std::sin(x / 3) * std::sin(y / 4),
                              1.0);
      add({x, y, z}, n);
    }
  const Eigen::Vector3d trunks[3] = {{3, 2, 0.2}, {-4, 5, 0.3}, {-2, -6, 0.25}};
  for (const auto& t : trunks)
    for (double h = 0; h <= 4; h += step)
      for (double a = 0; a < 2 * M_PI; a += step / t.z()) {
        const Eigen::Vector3d n(std::cos(a), std::sin(a), 0);
        add(Eigen::Vector3d(t.x(), t.y(), h) + t.z() * n, n);
      }
  for (double y = -8; y <= 0; y += step) // a wall x = 8
    for (double h = 0; h <= 3; h += step)
      add({8, y, h}, {-1, 0, 0});
  for (double x = 4; x <= 8; x += step) // and a wall y = 0 meeting it
    for (double h = 0; h <= 3; h += step)
      add({x, 0, h}, {0, -1, 0});
  return cloud;
}

/** A single plane z = 0 (noise-free), spacing `step`, half size `half`. */
template <typename PointT>
typename pcl::PointCloud<PointT>::Ptr
makePlane(double half = 10, double step = 0.25)
{
  auto cloud = pcl::make_shared<pcl::PointCloud<PointT>>();
  for (double x = -half; x <= half; x += step)
    for (double y = -half; y <= half; y += step)
      cloud->push_back(makePoint<PointT>({x, y, 0}, {0, 0, 1}));
  return cloud;
}

/** A long corridor along y: floor z = 0, walls x = +-1.5 (no feature along y). */
template <typename PointT>
typename pcl::PointCloud<PointT>::Ptr
makeCorridor(double step = 0.2)
{
  auto cloud = pcl::make_shared<pcl::PointCloud<PointT>>();
  for (double y = -20; y <= 20; y += step) {
    for (double x = -1.5; x <= 1.5; x += step)
      cloud->push_back(makePoint<PointT>({x, y, 0}, {0, 0, 1}));
    for (double h = 0; h <= 2.5; h += step) {
      cloud->push_back(makePoint<PointT>({-1.5, y, h}, {1, 0, 0}));
      cloud->push_back(makePoint<PointT>({1.5, y, h}, {-1, 0, 0}));
    }
  }
  return cloud;
}

/** Exactly rigid (double) transform from roll, pitch, yaw (rad) and translation. */
inline Eigen::Matrix4d
makeTransformD(double roll, double pitch, double yaw, const Eigen::Vector3d& t)
{
  Eigen::Affine3d T = Eigen::Translation3d(t)
                      * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())
                      * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY())
                      * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return T.matrix();
}

inline Eigen::Matrix4f
makeTransform(double roll, double pitch, double yaw, const Eigen::Vector3d& t)
{
  return makeTransformD(roll, pitch, yaw, t).cast<float>();
}

/** Translation (m) and rotation (rad) error between two rigid transforms. */
inline std::pair<double, double>
poseError(const Eigen::Matrix4f& A, const Eigen::Matrix4f& B)
{
  const Eigen::Matrix4d D = (A.cast<double>().inverse() * B.cast<double>());
  const double t = D.topRightCorner<3, 1>().norm();
  const double r = Eigen::AngleAxisd(Eigen::Matrix3d(D.topLeftCorner<3, 3>())).angle();
  return {t, r};
}

} // namespace ppi_test
