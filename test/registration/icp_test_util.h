// Helpers shared by the PenaltyIterativeClosestPoint tests.
#pragma once

#include "surfaces.h"

#include <pcl/common/transforms.h>
#include <pcl/registration/registration.h>

#include <random>

namespace ppi_test {

// Settings that let every test alignment run to convergence.
template <typename PointT>
inline void
configure(pcl::Registration<PointT, PointT>& reg)
{
  reg.setMaxCorrespondenceDistance(1.5);
  reg.setMaximumIterations(60);
  reg.setTransformationEpsilon(1e-9);
  reg.setEuclideanFitnessEpsilon(1e-12);
}

// Scene 2 (a second noise draw of the target's scene) moved 0.2 m / 0.1 m and
// 0.05 rad in yaw: the source of the tests that compare two runs of one alignment.
inline pcl::PointCloud<pcl::PointXYZ>::Ptr
offsetScene()
{
  auto src = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::transformPointCloud(*ppi_test::makeScene<pcl::PointXYZ>(0.01, 2),
                           *src,
                           makeTransform(0, 0, 0.05, {0.2, 0.1, 0}));
  return src;
}

// Scene 2 seen from T_true (the source whose true alignment to scene 1 is T_true), with
// 20 % clutter hovering over the ground (seeded): the robust kernels' test case.
inline pcl::PointCloud<pcl::PointXYZ>::Ptr
clutteredScene(const Eigen::Matrix4f& T_true)
{
  using P = pcl::PointXYZ;
  auto src = pcl::make_shared<pcl::PointCloud<P>>();
  pcl::transformPointCloud(
      *ppi_test::makeScene<P>(0.01, 2), *src, Eigen::Matrix4f(T_true.inverse()));
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-10, 10), h(0.2f, 1.2f);
  const std::size_t n = src->size();
  for (std::size_t i = 0; i < n / 5; ++i)
    src->push_back(P(u(rng), u(rng), h(rng)));
  return src;
}

} // namespace ppi_test
