// The mapper's outputs in ENU with PriorConfig::output_drift: a scan's pose and the
// map points it inserted move by the same offset, the registration itself does not
// change, and the outputs follow fixes from which the registered map drifts.
#include "box_scan.h"

#include <pcl_penalty_icp/mapper/mapper.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mp = pcl_penalty_icp::mapper;
namespace io = pcl_penalty_icp::io;

namespace {

struct WalkRun
{
  std::vector<io::StampedPose> trajectory;
  std::vector<Eigen::Vector3d> fixes;
  std::vector<std::size_t> inserted; ///< map points inserted per pose
  pcl::PointCloud<pcl::PointXYZ>::Ptr map;
  pcl::PointCloud<pcl::PointNormal>::Ptr map_with_normals;
};

/// A walk through the box room, 0.5 m per scan along x; the fixes (sigma 30 cm, a
/// float fix) drift from the room by 1 cm per scan in y, as the fixes do from a map
/// whose registrations drift, or (`turn`, rad) lie turned about the vertical through
/// the start, as they do from a map built with a wrong heading.
WalkRun
walk(mp::MapperMode mode, mp::OutputDrift drift, double turn = 0.0)
{
  mp::MapperConfig config;
  config.mode = mode;
  config.prior.output_drift = drift;
  config.prior.map_anchor_distance = 0.0; // the map frame on the first fix
  mp::Mapper mapper(config, io::Extrinsics());
  WalkRun r;
  for (std::size_t i = 0; i < 40; ++i) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(-10.0 + 0.5 * double(i), 0.0, 0.0);
    io::Frame f;
    f.index = i;
    f.stamp = 100.0 + 0.5 * double(i);
    f.scan = ppi_test::boxScan(T);
    io::GnssFix fix;
    fix.stamp = f.stamp;
    const Eigen::Vector3d start(-10.0, 0.0, 0.0);
    fix.position_enu
        = turn == 0.0
              ? Eigen::Vector3d(T.translation() + Eigen::Vector3d(0.0, 0.01 * i, 0.0))
              : Eigen::Vector3d(start
                                + Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ())
                                      * (T.translation() - start));
    fix.covariance = Eigen::Matrix3d::Identity() * 0.09;
    f.gnss = fix;
    r.fixes.push_back(fix.position_enu);
    r.inserted.push_back(mapper.process(f).points_inserted);
  }
  r.trajectory = mapper.trajectory();
  r.map = mapper.mapPoints();
  r.map_with_normals = mapper.mapCloud();
  return r;
}

double
meanDistanceToFixes(const WalkRun& r, std::size_t from)
{
  double s = 0.0;
  for (std::size_t k = from; k < r.fixes.size(); ++k)
    s += (r.trajectory[k].pose.translation() - r.fixes[k]).norm();
  return s / double(r.fixes.size() - from);
}

} // namespace

class OutputDriftModes : public ::testing::TestWithParam<mp::OutputDrift>
{
};

TEST_P(OutputDriftModes, PosesAndTheirScansPointsMoveTogether)
{
  const WalkRun none = walk(mp::MapperMode::PenaltyGnss, mp::OutputDrift::None);
  const WalkRun moved = walk(mp::MapperMode::PenaltyGnss, GetParam());
  ASSERT_EQ(none.trajectory.size(), moved.trajectory.size());
  ASSERT_EQ(none.map->size(), moved.map->size()); // the same registrations
  ASSERT_EQ(none.inserted, moved.inserted);
  std::vector<Eigen::Vector3d> shift;
  for (std::size_t k = 0; k < none.trajectory.size(); ++k) {
    EXPECT_TRUE(none.trajectory[k].pose.linear().isApprox(
        moved.trajectory[k].pose.linear(), 1e-12));
    shift.push_back(moved.trajectory[k].pose.translation()
                    - none.trajectory[k].pose.translation());
  }
  EXPECT_GT(shift.back().norm(), 0.1); // the outputs did move
  std::size_t i = 0;
  for (std::size_t k = 0; k < shift.size(); ++k)
    for (std::size_t n = 0; n < none.inserted[k]; ++n, ++i) {
      const Eigen::Vector3d d
          = ((*moved.map)[i].getVector3fMap() - (*none.map)[i].getVector3fMap())
                .cast<double>();
      ASSERT_LT((d - shift[k]).norm(), 1e-4) << "point " << i << " of scan " << k;
      const Eigen::Vector3d dn = ((*moved.map_with_normals)[i].getVector3fMap()
                                  - (*none.map_with_normals)[i].getVector3fMap())
                                     .cast<double>();
      ASSERT_LT((dn - shift[k]).norm(), 1e-4) << "point " << i << " of scan " << k;
    }
  EXPECT_EQ(i, none.map->size());
}

TEST_P(OutputDriftModes, OutputsFollowTheFixesTheMapDriftsFrom)
{
  // The room pins every registration, so without the correction the poses stay on
  // the room (a 30 cm fix barely moves a well-constrained scan) while the fixes drift
  // 40 cm away; with it the outputs follow the fixes (the filter's b, lagging them).
  const WalkRun none = walk(mp::MapperMode::PenaltyGnss, mp::OutputDrift::None);
  const WalkRun moved = walk(mp::MapperMode::PenaltyGnss, GetParam());
  const double d_none = meanDistanceToFixes(none, 20);
  const double d_moved = meanDistanceToFixes(moved, 20);
  EXPECT_GT(d_none, 0.2);
  EXPECT_LT(d_moved, 0.5 * d_none) << d_none;
}

INSTANTIATE_TEST_SUITE_P(Mapper,
                         OutputDriftModes,
                         ::testing::Values(mp::OutputDrift::Filtered,
                                           mp::OutputDrift::Smoothed));

TEST(Mapper, RigidOutputsMoveTheWholeMapAsOneBody)
{
  // The fixes lie turned by 3 deg about the start (at the end 0.98 m off the room):
  // the outputs turn and shift as one rigid body onto them, the map as crisp as
  // before (every pose and point by the same motion, the normals turned with it).
  const double turn = 3.0 * M_PI / 180.0;
  const WalkRun none = walk(mp::MapperMode::PenaltyGnss, mp::OutputDrift::None, turn);
  const WalkRun rigid = walk(mp::MapperMode::PenaltyGnss, mp::OutputDrift::Rigid, turn);
  ASSERT_EQ(none.trajectory.size(), rigid.trajectory.size());
  ASSERT_EQ(none.map->size(), rigid.map->size()); // the same registrations
  const Eigen::Isometry3d A
      = rigid.trajectory[0].pose * none.trajectory[0].pose.inverse();
  const Eigen::AngleAxisd aa(A.linear());
  EXPECT_NEAR(std::abs(aa.angle()), turn, 0.2 * turn);
  EXPECT_GT(std::abs(aa.axis().z()), 0.999); // about the vertical
  for (std::size_t k = 0; k < none.trajectory.size(); ++k)
    ASSERT_TRUE((A * none.trajectory[k].pose).isApprox(rigid.trajectory[k].pose, 1e-9))
        << "pose " << k;
  const Eigen::Affine3f Af(A.matrix().cast<float>());
  for (std::size_t i = 0; i < none.map->size(); ++i) {
    ASSERT_LT((Af * (*none.map)[i].getVector3fMap() - (*rigid.map)[i].getVector3fMap())
                  .norm(),
              1e-3)
        << "point " << i;
    const auto& n0 = (*none.map_with_normals)[i];
    const auto& n1 = (*rigid.map_with_normals)[i];
    ASSERT_LT(
        (Af.linear() * n0.getNormalVector3fMap() - n1.getNormalVector3fMap()).norm(),
        1e-4)
        << "normal " << i;
  }
  // The far end: about a metre off the fixes without the motion, on them with it.
  EXPECT_GT(meanDistanceToFixes(none, 30), 0.6);
  EXPECT_LT(meanDistanceToFixes(rigid, 30), 0.1) << meanDistanceToFixes(none, 30);
}

TEST(Mapper, OutputDriftLeavesModesWithoutFixAndRegistrationAlone)
{
  // Baseline has no fixes in its filter, prior no registrations: nothing to correct.
  for (const auto mode : {mp::MapperMode::Baseline, mp::MapperMode::Prior}) {
    const WalkRun none = walk(mode, mp::OutputDrift::None);
    for (const auto drift : {mp::OutputDrift::Smoothed, mp::OutputDrift::Rigid}) {
      const WalkRun moved = walk(mode, drift);
      ASSERT_EQ(none.trajectory.size(), moved.trajectory.size());
      for (std::size_t k = 0; k < none.trajectory.size(); ++k)
        EXPECT_TRUE(none.trajectory[k].pose.isApprox(moved.trajectory[k].pose, 0.0));
    }
  }
}

TEST(MapperConfig, OutputDriftNames)
{
  EXPECT_EQ(mp::parseOutputDrift("Smoothed"), mp::OutputDrift::Smoothed);
  EXPECT_EQ(mp::toString(mp::parseOutputDrift("filtered")), "filtered");
  EXPECT_EQ(mp::parseOutputDrift("RIGID"), mp::OutputDrift::Rigid);
  EXPECT_EQ(mp::toString(mp::OutputDrift::Rigid), "rigid");
  EXPECT_EQ(mp::toString(mp::MapperConfig().prior.output_drift), "rigid");
  EXPECT_THROW(mp::parseOutputDrift("rtk"), std::invalid_argument);
}
