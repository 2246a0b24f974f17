// The acceptance figure of motion compensation: `mini` (seed 1, one scan in
// 4) simulated with and without motion distortion and mapped in baseline mode. The
// crispness is the plane sigma of the scans stacked at each run's poses (one point in
// 4 of every scan, as the mapper used it: the same points in the two distorted runs),
// so epsilon insertion does not change what is compared. Deskew must remove at least
// half of the blur the distortion adds, and the RPE per 10 m must improve.
#include "../io/io_test_util.h"

#include <pcl_penalty_icp/eval/map_metrics.h>
#include <pcl_penalty_icp/eval/trajectory_metrics.h>
#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/mapper/deskew.h>
#include <pcl_penalty_icp/mapper/mapper.h>
#include <pcl_penalty_icp/mapper/scan_stack.h>
#include <pcl_penalty_icp/sim/simulate_dataset.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

using namespace pcl_penalty_icp;
namespace mp = pcl_penalty_icp::mapper;

namespace {

constexpr std::size_t kScans = 80; // ~130 m of mini at one scan in 4

struct MappedRun
{
  double plane_sigma = 0.0; ///< m, stacked scans
  double rpe10 = 0.0;       ///< m
  std::size_t deskewed = 0; ///< scans the mapper deskewed
};

/// The motion of the ground truth between scan i and the next (or the previous), as
/// the twist the constant-velocity deskew would have with perfect registrations.
mp::SweepMotion
groundTruthMotion(const io::NativeDataset& ds, std::size_t i)
{
  const auto& gt = ds.groundTruth();
  const std::size_t a = i + 1 < gt.size() ? i : i - 1;
  return mp::constantVelocityMotion(gt[a].pose.inverse() * gt[a + 1].pose,
                                    gt[a + 1].stamp - gt[a].stamp);
}

MappedRun
mapBaseline(const io::NativeDataset& ds,
            bool deskew,
            bool use_imu = true,
            bool oracle = false)
{
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Baseline;
  config.scan.deskew = deskew;
  config.scan.deskew_use_imu = use_imu;
  mp::Mapper mapper(config, ds.info().extrinsics);
  mp::ScanStack stack(4);
  MappedRun r;
  for (std::size_t i = 0; i < ds.size(); ++i) {
    io::Frame frame = ds.frame(i);
    if (oracle) {
      auto scan = pcl::make_shared<pcl::PointCloud<pcl::PointXYZI>>(*frame.scan);
      mp::deskewScan(*scan, frame.point_time, groundTruthMotion(ds, i));
      frame.scan = scan;
      frame.point_time.clear();
    }
    const mp::ScanReport rep = mapper.process(frame);
    stack.add(mapper);
    r.deskewed += rep.deskew.rfind("point-time", 0) == 0;
  }
  r.plane_sigma
      = eval::meanPlaneThickness(stack.cloud(mapper.trajectory()), 0.3, 20000);
  r.rpe10 = eval::relativePoseError(mapper.trajectory(), ds.groundTruth(), 10.0)
                .rmse_translation;
  return r;
}

} // namespace

TEST(DeskewMapping, RemovesAtLeastHalfOfTheDistortionBlurAndImprovesRpe)
{
  const auto dir = ppi_test::freshTempDir("deskew", "mini");
  MappedRun undistorted, raw, deskewed, deskewed_cv, oracle;
  {
    auto config = sim::presetConfig("mini");
    config.every_n = 4;
    config.max_scans = kScans;
    config.motion_distortion = false;
    sim::simulateDataset(config, (dir / "undistorted").string());
    config.motion_distortion = true;
    sim::simulateDataset(config, (dir / "distorted").string());
  }
  {
    const auto ds = io::NativeDataset::open((dir / "undistorted").string());
    EXPECT_EQ(ds->info().sweep.stamp, io::SweepTiming::Stamp::None);
    undistorted = mapBaseline(*ds, true);
    EXPECT_EQ(undistorted.deskewed, 0u); // no point times: nothing to deskew
  }
  {
    const auto ds = io::NativeDataset::open((dir / "distorted").string());
    EXPECT_EQ(ds->info().sweep.stamp, io::SweepTiming::Stamp::Start);
    raw = mapBaseline(*ds, false);
    deskewed = mapBaseline(*ds, true);
    deskewed_cv = mapBaseline(*ds, true, false);   // for the report: no IMU rate
    oracle = mapBaseline(*ds, false, false, true); // ... and the true motion
    EXPECT_GE(deskewed.deskewed + 2, ds->size());  // all but the first scans
  }
  std::filesystem::remove_all(dir);

  const double added = raw.plane_sigma - undistorted.plane_sigma;
  const double removed = raw.plane_sigma - deskewed.plane_sigma;
  std::cout << "baseline, stacked plane sigma: undistorted "
            << 100 * undistorted.plane_sigma << " cm, distorted "
            << 100 * raw.plane_sigma << " cm, deskewed " << 100 * deskewed.plane_sigma
            << " cm: " << 100 * removed / added << " % of the added blur removed\n"
            << "baseline RPE/10 m: undistorted " << undistorted.rpe10
            << " m, distorted " << raw.rpe10 << " m, deskewed " << deskewed.rpe10
            << " m\n"
            << "deskewed without the IMU rate: plane sigma "
            << 100 * deskewed_cv.plane_sigma << " cm, RPE/10 m " << deskewed_cv.rpe10
            << " m\n"
            << "deskewed with the ground truth's constant velocity: plane sigma "
            << 100 * oracle.plane_sigma << " cm, RPE/10 m " << oracle.rpe10 << " m\n";
  // The distortion must add a blur worth measuring (0.5 m of travel per sweep).
  EXPECT_GT(added, 0.002);
  EXPECT_GE(removed, 0.5 * added);
  EXPECT_LT(deskewed.rpe10, raw.rpe10);
}
