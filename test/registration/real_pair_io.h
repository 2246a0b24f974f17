// The shared registration pairs' helpers: a voxel-grid copy of a cloud and the 4x4
// reference transform of a pair, read from ../shared/data/registration.
#pragma once

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>

#include <Eigen/Core>

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace ppi_test {

template <typename P>
typename pcl::PointCloud<P>::Ptr
voxel(const typename pcl::PointCloud<P>::Ptr& in, float leaf)
{
  auto out = pcl::make_shared<pcl::PointCloud<P>>();
  pcl::VoxelGrid<P> vg;
  vg.setInputCloud(in);
  vg.setLeafSize(leaf, leaf, leaf);
  vg.filter(*out);
  return out;
}

inline Eigen::Matrix4f
readMatrix(const std::string& path)
{
  std::ifstream in(path);
  Eigen::Matrix4f M;
  for (int i = 0; i < 16; ++i)
    in >> M(i / 4, i % 4);
  EXPECT_TRUE(in.good() || in.eof()) << path;
  return M;
}

} // namespace ppi_test
