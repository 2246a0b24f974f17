// IMU model: magnetometer heading offset and wander, unbiased roll and pitch noise.
#include <pcl_penalty_icp/sim/imu_model.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace pcl_penalty_icp::sim;

TEST(SimImu, MagnetometerOffsetAndUnbiasedRollPitch)
{
  ImuConfig cfg;
  cfg.yaw_offset_deg = 18.0;
  const ImuModel imu(cfg, 4);
  const auto stamps = imu.stamps(0.0, 600.0);
  ASSERT_EQ(stamps.size(), 60001u);
  const auto truth = [](double t) {
    return Eigen::Matrix3d(
        (Eigen::AngleAxisd(0.01 * t, Eigen::Vector3d::UnitZ())
         * Eigen::AngleAxisd(0.05 * std::sin(t), Eigen::Vector3d::UnitY())
         * Eigen::AngleAxisd(0.04 * std::cos(0.7 * t), Eigen::Vector3d::UnitX()))
            .toRotationMatrix());
  };
  const auto samples = imu.simulate(stamps, truth);
  double yaw_sum = 0.0, r_sum = 0.0, r2 = 0.0, p_sum = 0.0, p2 = 0.0, wander_max = 0.0;
  for (const auto& s : samples) {
    const Eigen::Matrix3d R = s.orientation.toRotationMatrix();
    const Eigen::Matrix3d T = truth(s.stamp);
    const double roll = std::atan2(R(2, 1), R(2, 2)) - std::atan2(T(2, 1), T(2, 2));
    const double pitch = std::asin(-R(2, 0)) - std::asin(-T(2, 0));
    const double yaw = std::remainder(
        std::atan2(R(1, 0), R(0, 0)) - std::atan2(T(1, 0), T(0, 0)), 2 * M_PI);
    yaw_sum += yaw;
    r_sum += roll;
    r2 += roll * roll;
    p_sum += pitch;
    p2 += pitch * pitch;
    wander_max
        = std::max(wander_max, std::abs(imu.yawErrorAt(s.stamp) - 18.0 * M_PI / 180));
  }
  const double n = static_cast<double>(samples.size());
  const double deg = M_PI / 180.0;
  EXPECT_NEAR(yaw_sum / n, 18.0 * deg, 1.5 * deg);
  EXPECT_NEAR(r_sum / n, 0.0, 0.01 * deg);
  EXPECT_NEAR(p_sum / n, 0.0, 0.01 * deg);
  EXPECT_NEAR(std::sqrt(r2 / n), 0.15 * deg, 0.01 * deg);
  EXPECT_NEAR(std::sqrt(p2 / n), 0.15 * deg, 0.01 * deg);
  EXPECT_GT(wander_max, 0.3 * deg);
  EXPECT_LE(wander_max, 1.5 * deg + 1e-12);
}
