// End-to-end tests of the mapper on the simulated `mini` forest against its
// ground truth. The dataset is simulated once per test binary and every configuration
// is mapped once; the tests read the shared results.
#include "mapper_test_runs.h"

#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/mapper/mapper.h>
#include <pcl_penalty_icp/mapper/run_mapper.h>

#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>

namespace fs = std::filesystem;
namespace mp = pcl_penalty_icp::mapper;
namespace io = pcl_penalty_icp::io;

namespace {

constexpr int kEveryN = 4; // simulated scans written one in 4 (0.4 s apart)

struct Mini
{
  static constexpr const char* preset = "mini";
  static constexpr int every_n = kEveryN;
  static std::vector<mp::MapperMode>
  modes()
  {
    return {mp::MapperMode::Prior,
            mp::MapperMode::Baseline,
            mp::MapperMode::PenaltyGnss,
            mp::MapperMode::Penalty};
  }
};

class MiniMapping : public ppi_test::PresetFixture<Mini>
{
protected:
  static double
  thickness(mp::MapperMode mode)
  {
    return ppi_test::meanPlaneThickness(runs_->runs[mode].map, 0.5);
  }

  static double
  gnssSigmaAtEnd()
  {
    const double t = runs_->dataset->groundTruth().back().stamp;
    const io::GnssFix* best = nullptr;
    for (const auto& f : runs_->dataset->gnss())
      if (f.status != io::GnssStatus::NoFix
          && (!best || std::abs(f.stamp - t) < std::abs(best->stamp - t)))
        best = &f;
    return best ? std::sqrt(best->covariance.trace()) : NAN;
  }
};

// The penalty closes the loop: start-to-end gap within 3x the GNSS sigma there; and
// the acceptance bound on its ATE against the prior's.
TEST_F(MiniMapping, PenaltyClosesTheLoop)
{
  const auto& gt = runs_->dataset->groundTruth();
  const double sigma = gnssSigmaAtEnd();
  const double gap
      = ppi_test::loopGap(runs_->runs[mp::MapperMode::Penalty].trajectory, gt);
  const double ate
      = ppi_test::ateRms(runs_->runs[mp::MapperMode::Penalty].trajectory, gt);
  const double ate_prior
      = ppi_test::ateRms(runs_->runs[mp::MapperMode::Prior].trajectory, gt);
  std::cout << "GNSS sigma at the end " << sigma << " m; penalty gap " << gap
            << " m, ATE " << ate << " m (prior " << ate_prior << " m)\n";
  EXPECT_LE(gap, 3.0 * sigma);
  EXPECT_LE(ate, 1.5 * ate_prior);
  EXPECT_EQ(runs_->runs[mp::MapperMode::Penalty].trajectory.size(),
            runs_->dataset->size());
}

// "baseline does not close the loop" and "penalty-gnss shows the pitch drift that
// penalty removes" are checked on skidoo and lake (test_mapper_large.cpp), where the
// drift is large enough to call. On mini (bench_paper, one scan in 4) the baseline's
// error peaks at 1.8 m; its loop gap is 1.01 m against the penalty's 0.010 m, but its
// ATE only 1.5x the penalty's (0.78 vs 0.51 m), and the pitch error RMS is 0.42 deg
// for penalty-gnss against 0.11 deg for penalty.

// The penalty map is nearly as crisp as baseline, clearly crisper than prior. The
// bounds are acceptance figures, not measured values.
TEST_F(MiniMapping, PenaltyNearlyAsCrispAsBaselineAndCrisperThanPrior)
{
  const double prior = thickness(mp::MapperMode::Prior);
  const double base = thickness(mp::MapperMode::Baseline);
  const double pen = thickness(mp::MapperMode::Penalty);
  std::cout << "plane thickness (m): prior " << prior << " baseline " << base
            << " penalty " << pen << "\n";
  EXPECT_LE(pen, 1.25 * base); // within 25% of the baseline (acceptance)
  EXPECT_LE(pen, 0.8 * prior); // clearly crisper than GNSS + IMU alone
}

TEST_F(MiniMapping, HeadingOffsetWithinThreeDegrees)
{
  const double truth = std::stod(runs_->dataset->sensor().at("imu_yaw_offset_deg"));
  mp::MapperConfig config;
  const auto delta = mp::estimateHeadingOffset(
      runs_->dataset->gnss(), runs_->dataset->imu(), config.prior);
  ASSERT_TRUE(delta.has_value());
  std::cout << "heading offset: estimated " << *delta * 180 / M_PI << " deg, simulated "
            << truth << " deg\n";
  EXPECT_NEAR(*delta * 180 / M_PI, truth, 3.0);
  // The mapper's running (corrected) offset stays there too.
  EXPECT_TRUE(runs_->runs[mp::MapperMode::Penalty].heading_known);
  EXPECT_NEAR(
      runs_->runs[mp::MapperMode::Penalty].heading_offset * 180 / M_PI, truth, 3.0);
}

TEST_F(MiniMapping, EpsilonInsertionKeepsPointsApart)
{
  const auto& map = runs_->runs[mp::MapperMode::Penalty].map;
  const double eps = mp::MapperConfig().map.epsilon;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(map);
  pcl::Indices idx;
  std::vector<float> d2;
  double closest = 1e9;
  for (std::size_t i = 0; i < map->size(); i += 7) {
    tree.nearestKSearch((*map)[i], 2, idx, d2);
    closest = std::min<double>(closest, std::sqrt(d2[1]));
  }
  EXPECT_GE(closest, eps * (1.0 - 1e-4));
}

std::size_t
report_cut_size(const mp::Mapper& mapper)
{
  return mapper.reports().back().points_in_cut_map;
}

TEST_F(MiniMapping, CutMapPointsLieWithinRmax)
{
  for (const mp::MapIndex index : {mp::MapIndex::Rebuild, mp::MapIndex::Incremental}) {
    SCOPED_TRACE(mp::toString(index));
    mp::MapperConfig config;
    config.mode = mp::MapperMode::Baseline;
    config.map.r_max = 25.0;
    config.map_index.type = index;
    mp::Mapper mapper(config, runs_->dataset->info().extrinsics);
    std::size_t checked = 0;
    for (std::size_t i = 0; i < std::min<std::size_t>(60, runs_->dataset->size());
         ++i) {
      const auto report = mapper.process(runs_->dataset->frame(i));
      if (i == 0)
        continue;
      // The cut map is in the map frame; the trajectory is in ENU (map + offset).
      const Eigen::Vector3d sensor
          = mapper.trajectory().back().pose.translation() - mapper.mapOffset();
      double farthest = 0;
      if (index == mp::MapIndex::Rebuild) {
        if (!mapper.cutMap().cloud())
          continue;
        for (const auto& p : *mapper.cutMap().cloud())
          farthest
              = std::max(farthest, (p.getVector3fMap().cast<double>() - sensor).norm());
        EXPECT_EQ(report.points_in_cut_map, mapper.cutMap().size());
      } else {
        // The loaded tiles reach past r_max; what the registration can match (the
        // search's answers for every loaded point) lies within it.
        const auto* cut = mapper.incrementalCutMap();
        ASSERT_NE(cut, nullptr);
        for (const auto& p : *cut->cloud()) {
          if (!std::isfinite(p.x))
            continue;
          std::size_t nn;
          float d2;
          cut->search()->knnSearch(p.data, 1, 1, &nn, &d2);
          if (nn != mp::TargetGrid::npos)
            farthest = std::max(
                farthest,
                ((*cut->cloud())[nn].getVector3fMap().cast<double>() - sensor).norm());
        }
        // The registration's count, before this scan's own points were filed.
        EXPECT_LE(report.points_in_cut_map, cut->size());
        EXPECT_GT(report.points_in_cut_map, 0u);
      }
      EXPECT_LE(farthest, config.map.r_max) << "scan " << i;
      EXPECT_GT(farthest, 0.5 * config.map.r_max) << "scan " << i;
      ++checked;
    }
    EXPECT_GT(checked, 50u);
    // The cut is smaller than the map once the platform has moved away.
    EXPECT_LT(report_cut_size(mapper), mapper.localMap().targetSize());
  }
}

TEST_F(MiniMapping, RunMapperWritesOutputsAndStopsCleanly)
{
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Penalty;
  mp::RunOptions options;
  options.max_scans = 12;
  std::ostringstream log;
  options.log = &log;
  const auto out = (runs_->dir / "run").string();
  const auto s = mp::runMapper(*runs_->dataset, config, out, options);
  EXPECT_EQ(s.scans_processed, 12u);
  for (const auto* f : {"map.pcd", "trajectory.tum", "scans.csv", "summary.txt"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  EXPECT_EQ(io::readTum(out + "/trajectory.tum").size(), 12u);
  pcl::PointCloud<pcl::PointNormal> map;
  ASSERT_EQ(pcl::io::loadPCDFile(out + "/map.pcd", map), 0);
  EXPECT_EQ(map.size(), s.map_points);
  std::size_t with_normal = 0;
  for (const auto& p : map)
    with_normal += std::isfinite(p.normal_x) ? 1 : 0;
  EXPECT_GT(with_normal, map.size() / 2);
  std::ifstream csv(out + "/scans.csv");
  std::string line;
  std::size_t rows = 0;
  while (std::getline(csv, line))
    ++rows;
  EXPECT_EQ(rows, 13u);
  EXPECT_GT(s.bytes_per_point, 0.0);

  // A stop request (what SIGINT sets) ends the run early and still writes.
  std::atomic<bool> stop{true};
  options.stop = &stop;
  const auto s2
      = mp::runMapper(*runs_->dataset, config, (runs_->dir / "run2").string(), options);
  EXPECT_TRUE(s2.interrupted);
  EXPECT_TRUE(fs::exists(runs_->dir / "run2" / "summary.txt"));
}

// Target: at most 48 bytes per map point (the paper: ~76), already after 12 scans,
// where the map's fixed costs (blocks, hash shards) weigh most (25-32 on lake).
TEST_F(MiniMapping, MapStaysUnder48BytesPerPoint)
{
  mp::MapperConfig config;
  mp::RunOptions options;
  options.max_scans = 12;
  const auto s = mp::runMapper(
      *runs_->dataset, config, (runs_->dir / "bytes").string(), options);
  EXPECT_LE(s.bytes_per_point, 48.0);
}

} // namespace
