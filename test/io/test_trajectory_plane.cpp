// fitTrajectoryPlane on trajectories with known planes.
#include <pcl_penalty_icp/io/trajectory_plane.h>

#include <gtest/gtest.h>

#include <cmath>

using pcl_penalty_icp::io::fitTrajectoryPlane;
using pcl_penalty_icp::io::StampedPose;

namespace {

StampedPose
at(const Eigen::Vector3d& p)
{
  StampedPose s;
  s.pose.translation() = p;
  return s;
}

} // namespace

TEST(TrajectoryPlane, FindsTheTiltedPlaneOfATurningDrive)
{
  // A drive turning through 100 degrees on a flat road, seen from a sensor tilted 2
  // deg: the positions lie in the plane whose normal is the tilted up axis.
  const Eigen::Matrix3d tilt
      = Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d(1, 1, 0).normalized())
            .matrix();
  std::vector<StampedPose> t;
  for (int i = 0; i < 60; ++i) {
    const double a = 0.03 * i;
    t.push_back(
        at(tilt * Eigen::Vector3d(20 * std::sin(a), 20 * (1 - std::cos(a)), 0)));
  }
  const auto plane = fitTrajectoryPlane(t);
  EXPECT_FALSE(plane.degenerate);
  EXPECT_NEAR(plane.normal.dot(tilt * Eigen::Vector3d::UnitZ()), 1.0, 1e-12);
  EXPECT_LT(plane.rms_m, 1e-9);

  // A 5 cm bump in the middle shows in the residual.
  t[30].pose.translation() += 0.05 * plane.normal;
  const auto bumped = fitTrajectoryPlane(t);
  EXPECT_GT(bumped.max_m, 0.04);
  EXPECT_GT(bumped.rms_m, 0.004);
}

TEST(TrajectoryPlane, AStraightLineGivesThePlaneClosestToHorizontal)
{
  // Climbing at 10% along x: the normal is perpendicular to the line, in the x-z plane.
  std::vector<StampedPose> t;
  for (int i = 0; i < 10; ++i)
    t.push_back(at(Eigen::Vector3d(i, 0, 0.1 * i)));
  const auto plane = fitTrajectoryPlane(t);
  EXPECT_TRUE(plane.degenerate);
  EXPECT_NEAR(plane.normal.dot(Eigen::Vector3d(1, 0, 0.1).normalized()), 0.0, 1e-12);
  EXPECT_NEAR(plane.normal.y(), 0.0, 1e-12);
  EXPECT_GT(plane.normal.z(), 0.99);

  // Nearly straight: 2 cm of lateral wiggle and 5 mm of height noise over 50 m. A
  // fitted plane would turn about the line with the noise; the horizontal-most one
  // through the line is kept.
  std::vector<StampedPose> wiggle;
  for (int i = 0; i < 50; ++i)
    wiggle.push_back(
        at(Eigen::Vector3d(i, 0.02 * std::sin(0.7 * i), 0.005 * std::cos(1.3 * i))));
  const auto nearly = fitTrajectoryPlane(wiggle);
  EXPECT_TRUE(nearly.degenerate);
  EXPECT_GT(nearly.normal.z(), 0.999);

  // A vertical line has no horizontal: x.
  std::vector<StampedPose> up;
  for (int i = 0; i < 3; ++i)
    up.push_back(at(Eigen::Vector3d(0, 0, i)));
  EXPECT_NEAR(std::abs(fitTrajectoryPlane(up).normal.x()), 1.0, 1e-12);
}

TEST(TrajectoryPlane, NoPositionsOrOnePointGiveZ)
{
  EXPECT_TRUE(fitTrajectoryPlane({}).degenerate);
  EXPECT_EQ(fitTrajectoryPlane({}).normal, Eigen::Vector3d::UnitZ());
  std::vector<StampedPose> still(4, at(Eigen::Vector3d(3, 4, 5)));
  still.push_back(at(Eigen::Vector3d(NAN, 0, 0))); // skipped
  const auto plane = fitTrajectoryPlane(still);
  EXPECT_TRUE(plane.degenerate);
  EXPECT_EQ(plane.normal, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(plane.rms_m, 0.0);
}
