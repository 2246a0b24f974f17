#include <pcl_penalty_icp/sim/platform.h>

#include <cmath>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace sim {

void
PlatformConfig::validate() const
{
  if (!lidar_position_body.allFinite() || !imu_position_body.allFinite()
      || !gnss_antenna_body.allFinite())
    throw std::invalid_argument("sim::PlatformConfig: lever arms must be finite");
  if (!(lidar_tilt_deg >= 0.0 && lidar_tilt_deg <= 90.0))
    throw std::invalid_argument(
        "sim::PlatformConfig: lidar_tilt_deg must lie in [0, 90]");
}

Eigen::Isometry3d
PlatformConfig::T_body_lidar() const
{
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear()
      = Eigen::AngleAxisd(lidar_tilt_deg * M_PI / 180.0, Eigen::Vector3d::UnitY())
            .toRotationMatrix();
  T.translation() = lidar_position_body;
  return T;
}

Eigen::Isometry3d
PlatformConfig::T_body_imu() const
{
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = imu_position_body;
  return T;
}

} // namespace sim
} // namespace pcl_penalty_icp
