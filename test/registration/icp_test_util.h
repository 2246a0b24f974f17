// Helpers shared by the PenaltyIterativeClosestPoint tests.
#pragma once

#include "surfaces.h"

#include <pcl/common/transforms.h>
#include <pcl/registration/registration.h>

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

} // namespace ppi_test
