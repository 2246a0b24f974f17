// Simulating a preset and mapping it in one configuration, for the end-to-end mapper
// tests (mini in test_mapper.cpp, lake in test_mapper_lake.cpp).
#pragma once

#include "../io/io_test_util.h"
#include "mapper_test_metrics.h"

#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/mapper/mapper.h>
#include <pcl_penalty_icp/sim/simulate_dataset.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace ppi_test {

namespace mp = pcl_penalty_icp::mapper;

struct ModeRun
{
  std::vector<StampedPose> trajectory;
  pcl::PointCloud<pcl::PointXYZ>::Ptr map;
  std::size_t fallbacks = 0;
  double heading_offset = 0;
  bool heading_known = false;
  double seconds = 0;
};

/// Simulates `preset` (seed 1, one scan in `every_n`) into `dir` and opens it.
inline std::shared_ptr<pcl_penalty_icp::io::NativeDataset>
simulatePreset(const std::string& preset, int every_n, const std::filesystem::path& dir)
{
  auto config = pcl_penalty_icp::sim::presetConfig(preset);
  config.every_n = every_n;
  pcl_penalty_icp::sim::simulateDataset(config, dir.string());
  return pcl_penalty_icp::io::NativeDataset::open(dir.string());
}

/// Maps the whole dataset in `mode` with the default configuration, as penalty_mapper
/// does (heading offset from the first stretch of GNSS track), and prints a summary.
inline ModeRun
mapDataset(const pcl_penalty_icp::io::NativeDataset& dataset, mp::MapperMode mode)
{
  mp::MapperConfig config;
  config.mode = mode;
  const auto t0 = std::chrono::steady_clock::now();
  mp::Mapper mapper(config, dataset.info().extrinsics);
  const auto delta
      = mp::estimateHeadingOffset(dataset.gnss(), dataset.imu(), config.prior);
  if (delta)
    mapper.setHeadingOffset(*delta);
  for (std::size_t i = 0; i < dataset.size(); ++i)
    mapper.process(dataset.frame(i));
  ModeRun r;
  r.trajectory = mapper.trajectory();
  r.map = mapper.mapPoints();
  r.fallbacks = mapper.fallbacks();
  r.heading_offset = mapper.headingOffset();
  r.heading_known = mapper.headingOffsetKnown();
  r.seconds
      = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[" << dataset.preset() << " " << mp::toString(mode) << "] ATE "
            << ateRms(r.trajectory, dataset.groundTruth()) << " m, gap "
            << loopGap(r.trajectory, dataset.groundTruth()) << " m, map "
            << r.map->size() << " pts, fallbacks " << r.fallbacks << ", "
            << r.seconds / dataset.size() * 1000 << " ms/scan\n";
  return r;
}

/// A preset simulated into a fresh folder and mapped in some configurations; the
/// folder goes with it.
struct PresetRuns
{
  std::filesystem::path dir;
  std::shared_ptr<pcl_penalty_icp::io::NativeDataset> dataset;
  std::map<mp::MapperMode, ModeRun> runs;

  PresetRuns(const std::string& preset,
             int every_n,
             const std::vector<mp::MapperMode>& modes)
  : dir(freshTempDir("mapper", preset))
  {
    dataset = simulatePreset(preset, every_n, dir / preset);
    for (const auto mode : modes)
      runs[mode] = mapDataset(*dataset, mode);
  }
  ~PresetRuns()
  {
    dataset.reset();
    std::filesystem::remove_all(dir);
  }
  PresetRuns(const PresetRuns&) = delete;
  PresetRuns& operator=(const PresetRuns&) = delete;

  const std::vector<StampedPose>&
  trajectory(mp::MapperMode mode)
  {
    return runs.at(mode).trajectory;
  }
};

/// A fixture whose suite simulates and maps one preset once: Spec has `preset`,
/// `every_n` and `modes()`; the tests read runs_.
template <typename Spec> class PresetFixture : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    runs_ = std::make_unique<PresetRuns>(Spec::preset, Spec::every_n, Spec::modes());
  }
  static void
  TearDownTestSuite()
  {
    runs_.reset();
  }
  static inline std::unique_ptr<PresetRuns> runs_;
};

/// Pitch error RMS (rad) of a trajectory over poses [first, last].
inline double
pitchRms(const std::vector<StampedPose>& est,
         const std::vector<StampedPose>& gt,
         std::size_t first,
         std::size_t last)
{
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = first; i <= last && i < est.size() && i < gt.size(); ++i) {
    const double e = pitchError(est[i].pose, gt[i].pose);
    sum += e * e;
    ++n;
  }
  return n ? std::sqrt(sum / n) : NAN;
}

} // namespace ppi_test
