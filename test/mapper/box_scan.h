// A synthetic room for the mapper tests: floor and three walls seen from inside.
#pragma once

#include <pcl/common/transforms.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <cmath>

namespace ppi_test {

/// The room in the frame of a scan at T_map_scan.
inline pcl::PointCloud<pcl::PointXYZI>::Ptr
boxScan(const Eigen::Isometry3d& T_map_scan)
{
  auto scan = pcl::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  pcl::PointCloud<pcl::PointXYZI> world;
  for (float a = -20; a <= 20; a += 0.2f)
    for (float b = -20; b <= 20; b += 0.2f) {
      pcl::PointXYZI p;
      p.intensity = 1;
      p.getVector3fMap() = Eigen::Vector3f(a, b, -1.5f + 0.02f * std::sin(a));
      world.push_back(p);
      if (b > -2 && b < 6) {
        p.getVector3fMap() = Eigen::Vector3f(a, 20.f, b);
        world.push_back(p);
        p.getVector3fMap() = Eigen::Vector3f(20.f, a, b);
        world.push_back(p);
        p.getVector3fMap() = Eigen::Vector3f(-20.f + 0.1f * std::cos(a), a, b);
        world.push_back(p);
      }
    }
  pcl::transformPointCloud(world, *scan, T_map_scan.inverse().matrix().cast<float>());
  return scan;
}

} // namespace ppi_test
