// The map anchor: where the map frame lies in ENU, from the first metres of fixes.
#include "box_scan.h"

#include <pcl_penalty_icp/mapper/map_anchor.h>
#include <pcl_penalty_icp/mapper/mapper.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

namespace mp = pcl_penalty_icp::mapper;
namespace io = pcl_penalty_icp::io;

namespace {

struct AnchorRun
{
  std::vector<io::StampedPose> trajectory;
  Eigen::Vector3d offset;
  float map_max_x = 0.f;
};

/// The platform stands in the box at the ENU origin. The first fix is RTK float and
/// off by its sigma (1 m on each axis); the next four are RTK fixed at the truth. The
/// outputs as the anchor places them (`none`), unless `drift` says otherwise.
AnchorRun
runWithPoorFirstFix(double map_anchor_distance,
                    bool expect_no_fallback = true,
                    mp::OutputDrift drift = mp::OutputDrift::None)
{
  mp::MapperConfig config;
  config.mode = mp::MapperMode::PenaltyGnss;
  config.prior.map_anchor_distance = map_anchor_distance;
  config.prior.output_drift = drift;
  mp::Mapper mapper(config, io::Extrinsics());
  io::Frame f;
  io::GnssFix fix;
  for (int k = 0; k < 5; ++k) {
    f.stamp = fix.stamp = 1.0 + 0.2 * k;
    f.scan = ppi_test::boxScan(Eigen::Isometry3d::Identity());
    fix.status = k == 0 ? io::GnssStatus::Float : io::GnssStatus::Fixed;
    fix.position_enu = k == 0 ? Eigen::Vector3d(1, -1, 1) : Eigen::Vector3d::Zero();
    fix.covariance = (k == 0 ? 1.0 : 1e-4) * Eigen::Matrix3d::Identity();
    f.gnss = fix;
    const auto r = mapper.process(f);
    if (expect_no_fallback) {
      EXPECT_FALSE(r.fallback) << "scan " << k << ", map_anchor_distance "
                               << map_anchor_distance << ": " << r.fallback_reason;
    }
  }
  AnchorRun out{mapper.trajectory(), mapper.mapOffset()};
  const auto map = mapper.mapPoints(); // keep the cloud alive while iterating
  for (const auto& p : *map)
    out.map_max_x = std::max(out.map_max_x, p.x);
  return out;
}

TEST(Mapper, PoorFirstFixDoesNotAnchorTheMap)
{
  // The map's offset is the covariance-weighted mean of fix - antenna over the first
  // metres: the RTK fixes place the map and every pose, the first one included.
  const AnchorRun run = runWithPoorFirstFix(50.0);
  ASSERT_EQ(run.trajectory.size(), 5u);
  for (const auto& p : run.trajectory)
    EXPECT_LT(p.pose.translation().norm(), 0.05) << "pose at " << p.stamp;
  EXPECT_LT((run.offset - Eigen::Vector3d(-1, 1, -1)).norm(), 0.05);
  EXPECT_NEAR(run.map_max_x, 20.f, 0.05f); // the wall at x = 20 m
  // map_anchor_distance = 0: anchored on the first fix, the first pose and the first
  // scan's points stay 1.7 m off. The RTK penalties then pull the later scans toward
  // the truth, against the map; the scans torn between the two fall outside the
  // prior's gate and fall back (not inserted) rather than doubling the walls.
  const AnchorRun first = runWithPoorFirstFix(0.0, false);
  EXPECT_GT(first.trajectory.front().pose.translation().norm(), 1.5);
  EXPECT_GT(first.map_max_x, 20.5f);
  // The outputs placed by every accepted fix (`rigid`, the default) are on the truth
  // even then: the four RTK fixes outweigh the float one.
  const AnchorRun rigid = runWithPoorFirstFix(0.0, false, mp::OutputDrift::Rigid);
  EXPECT_LT(rigid.trajectory.front().pose.translation().norm(), 0.05);
  EXPECT_NEAR(rigid.map_max_x, 20.f, 0.05f);
}

TEST(Mapper, StartAtSpeedDoesNotMoveTheMap)
{
  // The platform is already driving at 6 m/s when the mapper starts; every fix is RTK
  // at the truth. The second scan's prediction (the first pose: the velocity is not
  // known yet) is 3 m behind its fix, with a covariance that says so: that gap is the
  // unknown velocity, not the map's offset, so the anchor stays at 0 (it used to move
  // the map by half the gap, 1.5 m, weighing the prediction like a registration).
  mp::MapperConfig config;
  config.mode = mp::MapperMode::PenaltyGnss;
  mp::Mapper mapper(config, io::Extrinsics());
  for (int k = 0; k < 4; ++k) {
    io::Frame f;
    io::GnssFix fix;
    const Eigen::Isometry3d T(Eigen::Translation3d(3.0 * k - 4.5, 0.0, 0.0));
    f.stamp = fix.stamp = 1.0 + 0.5 * k;
    f.scan = ppi_test::boxScan(T);
    fix.status = io::GnssStatus::Fixed;
    fix.position_enu = T.translation();
    fix.covariance = 1e-4 * Eigen::Matrix3d::Identity();
    f.gnss = fix;
    const auto r = mapper.process(f);
    EXPECT_FALSE(r.fallback) << "scan " << k << ": " << r.fallback_reason;
  }
  EXPECT_LT(mapper.mapOffset().norm(), 0.05);
  ASSERT_EQ(mapper.trajectory().size(), 4u);
  for (int k = 0; k < 4; ++k)
    EXPECT_LT((mapper.trajectory()[k].pose.translation()
               - Eigen::Vector3d(3.0 * k - 4.5, 0.0, 0.0))
                  .norm(),
              0.05)
        << "scan " << k;
}

TEST(MapAnchor, WeightsByCovarianceAndFreezesAfterTheWindow)
{
  mp::MapAnchor anchor(10.0);
  EXPECT_EQ(anchor.estimate(Eigen::Vector3d(7, 7, 7)), Eigen::Vector3d(7, 7, 7));
  anchor.add(
      Eigen::Vector3d(2, 0, 0), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  anchor.add(Eigen::Vector3d(0, 0, 0),
             0.25 * Eigen::Matrix3d::Identity(),
             Eigen::Vector3d::Zero());
  EXPECT_NEAR(
      anchor.estimate(Eigen::Vector3d::Zero()).x(), 0.4, 1e-12); // (2*1 + 0*4) / 5
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(2, 2) = -1.0; // not a covariance: ignored
  anchor.add(Eigen::Vector3d(100, 0, 0), bad, Eigen::Vector3d::Zero());
  EXPECT_NEAR(anchor.estimate(Eigen::Vector3d::Zero()).x(), 0.4, 1e-12);
  EXPECT_TRUE(anchor.active());
  anchor.travel(10.0);
  EXPECT_FALSE(anchor.active());
  EXPECT_FALSE(mp::MapAnchor(0.0).active());
  mp::MapperConfig config;
  config.prior.map_anchor_distance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(config.validate(), std::invalid_argument);
}

} // namespace
