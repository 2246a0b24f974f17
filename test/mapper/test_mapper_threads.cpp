// The mapper's one parallelism setting: poses and maps are the same for 1, 2 and the
// default thread count (the parallel stages run, the scans are large enough), with
// both map indexes.
#include "box_scan.h"

#include <pcl_penalty_icp/mapper/mapper.h>

#include <gtest/gtest.h>

#include <vector>

namespace mp = pcl_penalty_icp::mapper;
namespace io = pcl_penalty_icp::io;

namespace {

struct Result
{
  std::vector<Eigen::Matrix4d> poses;
  std::size_t map_size = 0;
};

Result
mapBox(mp::MapIndex index, int threads)
{
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Baseline;
  config.map_index.type = index;
  config.parallelism.threads = threads;
  config.parallelism.min_points_for_threads_gaussians = 64; // every stage in parallel
  config.parallelism.min_points_for_threads_search = 64;
  config.parallelism.min_pairs_for_threads_accumulation = 64;
  mp::Mapper mapper(config, io::Extrinsics());
  for (int i = 0; i < 6; ++i) {
    io::Frame f;
    f.index = i;
    f.stamp = 1.0 + 0.1 * i;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0.3 * i, 0.05 * i, 0.0);
    T.linear()
        = Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    f.scan = ppi_test::boxScan(T);
    const auto r = mapper.process(f);
    EXPECT_FALSE(r.fallback) << r.fallback_reason;
  }
  Result out;
  for (const auto& p : mapper.trajectory())
    out.poses.push_back(p.pose.matrix());
  out.map_size = mapper.mapSize();
  return out;
}

TEST(MapperThreads, SameMapAndPosesForAnyThreadCount)
{
  for (const mp::MapIndex index : {mp::MapIndex::Incremental, mp::MapIndex::Rebuild}) {
    SCOPED_TRACE(mp::toString(index));
    const Result one = mapBox(index, 1);
    for (const int threads : {2, 0}) {
      const Result other = mapBox(index, threads);
      EXPECT_EQ(other.map_size, one.map_size) << threads << " threads";
      ASSERT_EQ(other.poses.size(), one.poses.size());
      for (std::size_t i = 0; i < one.poses.size(); ++i)
        EXPECT_EQ(other.poses[i], one.poses[i]) << threads << " threads, scan " << i;
    }
    // And the registration followed the motion (0.3 m per scan along x).
    EXPECT_NEAR(one.poses.back()(0, 3), 1.5, 0.05);
  }
}

TEST(MapperThreads, ParallelismIsValidatedAndReadFromYaml)
{
  mp::MapperConfig bad;
  bad.parallelism.threads = -2;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  try {
    bad.validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos) << e.what();
  }
  mp::MapperConfig c;
  c.parallelism.threads = 3;
  c.parallelism.min_points_for_threads_search = 777;
  const std::string yaml = mp::toYaml(c);
  EXPECT_NE(yaml.find("parallelism:"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("threads: 3"), std::string::npos) << yaml;
}

} // namespace
