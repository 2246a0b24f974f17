// simulateDataset: same seed same bytes, different seeds different data, and the
// written dataset reads back identically through io::NativeDataset.
#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/sim/simulate_dataset.h>
#include <pcl_penalty_icp/sim/simulation.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp;
using namespace pcl_penalty_icp::sim;

namespace {

std::string
tempDir(const std::string& name)
{
  const fs::path p = fs::temp_directory_path() / ("ppi_test_sim_" + name);
  fs::remove_all(p);
  return p.string();
}

std::string
slurp(const fs::path& p)
{
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Relative path -> bytes of every file under dir.
std::map<std::string, std::string>
allFiles(const std::string& dir)
{
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      out[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return out;
}

SimulationConfig
smallMini(std::uint64_t seed)
{
  SimulationConfig c = presetConfig("mini");
  c.seed = seed;
  c.every_n = 40; // ~20 scans across the whole loop
  c.motion_distortion = true;
  c.snow_rate = 0.001;
  return c;
}

} // namespace

TEST(SimDataset, SameSeedSameBytesDifferentSeedDifferentData)
{
  const std::string a = tempDir("a"), b = tempDir("b"), c = tempDir("c");
  const SimulationSummary sa = simulateDataset(smallMini(1), a);
  simulateDataset(smallMini(1), b);
  simulateDataset(smallMini(2), c);
  EXPECT_GT(sa.scans_written, 15u);
  EXPECT_GT(sa.points_written, sa.scans_written * 10000);
  EXPECT_GT(sa.bytes_on_disk, 1000000u);
  const auto fa = allFiles(a), fb = allFiles(b), fc = allFiles(c);
  ASSERT_EQ(fa.size(), fb.size());
  EXPECT_GT(fa.size(), 5u);
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.count(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name << " differs for the same seed";
  }
  EXPECT_NE(fa.at("gnss.csv"), fc.at("gnss.csv"));
  EXPECT_NE(fa.at("groundtruth.tum"), fc.at("groundtruth.tum"));
  int same_scans = 0;
  for (const auto& [name, bytes] : fa)
    if (name.rfind("scans/", 0) == 0 && fc.count(name) && fc.at(name) == bytes)
      ++same_scans;
  EXPECT_EQ(same_scans, 0);
  for (const auto& d : {a, b, c})
    fs::remove_all(d);
}

TEST(SimDataset, ReadsBackIdenticallyThroughTheNativeReader)
{
  const std::string dir = tempDir("roundtrip");
  SimulationConfig config = smallMini(3);
  config.imu.yaw_offset_deg = 16.5;
  simulateDataset(config, dir);

  // What was written, regenerated in memory (deterministic).
  const Simulation sim(config);
  const auto written = sim.writtenScans();
  const auto gnss = GnssModel::fixes(sim.gnss());
  std::vector<double> stamps;
  for (std::size_t i : written)
    stamps.push_back(sim.scanStamp(i));
  const auto imu = sim.imu(stamps);

  const auto ds = io::NativeDataset::open(dir);
  ASSERT_EQ(ds->size(), written.size());
  EXPECT_EQ(ds->preset(), "mini");
  EXPECT_EQ(ds->seed(), 3u);
  EXPECT_EQ(ds->name(), "sim_mini");
  EXPECT_EQ(ds->sensor().at("imu_yaw_offset_deg"), "16.5");
  EXPECT_EQ(ds->sensor(), sim.sensorNotes(written));
  const int first = std::stoi(ds->sensor().at("open_straight_first_scan"));
  const int last = std::stoi(ds->sensor().at("open_straight_last_scan"));
  EXPECT_GE(first, 0);
  EXPECT_GE(last, first);
  const io::Extrinsics ex = sim.extrinsics();
  EXPECT_TRUE(ds->info().extrinsics.T_scan_imu.matrix().isApprox(ex.T_scan_imu.matrix(),
                                                                 1e-15));
  EXPECT_TRUE(ds->info().extrinsics.gnss_lever_arm_scan.isApprox(ex.gnss_lever_arm_scan,
                                                                 1e-15));
  ASSERT_TRUE(ds->info().enu_origin_lat_lon_alt.has_value());
  EXPECT_TRUE(
      ds->info().enu_origin_lat_lon_alt->isApprox(config.enu_origin_lat_lon_alt));

  // Scans: identical points, intensities and per-point times.
  for (std::size_t k = 0; k < written.size(); ++k) {
    const io::Frame f = ds->frame(k);
    const LidarScan s = sim.scan(written[k]);
    EXPECT_DOUBLE_EQ(f.stamp, stamps[k]);
    ASSERT_EQ(f.scan->size(), s.cloud.size()) << "scan " << k;
    ASSERT_EQ(f.point_time, s.point_time) << "scan " << k;
    for (std::size_t p = 0; p < s.cloud.size(); ++p) {
      const auto& x = f.scan->points[p];
      const auto& y = s.cloud.points[p];
      ASSERT_TRUE(x.x == y.x && x.y == y.y && x.z == y.z && x.intensity == y.intensity)
          << "scan " << k << " point " << p;
    }
  }
  // Streams.
  ASSERT_EQ(ds->gnss().size(), gnss.size());
  for (std::size_t k = 0; k < gnss.size(); ++k) {
    EXPECT_DOUBLE_EQ(ds->gnss()[k].stamp, gnss[k].stamp);
    EXPECT_EQ(ds->gnss()[k].status, gnss[k].status);
    EXPECT_TRUE(ds->gnss()[k].position_enu == gnss[k].position_enu) << k;
    EXPECT_TRUE(ds->gnss()[k].covariance == gnss[k].covariance) << k;
  }
  ASSERT_EQ(ds->imu().size(), imu.size());
  for (std::size_t k = 0; k < imu.size(); k += 97) {
    EXPECT_DOUBLE_EQ(ds->imu()[k].stamp, imu[k].stamp);
    EXPECT_TRUE(ds->imu()[k].orientation.coeffs() == imu[k].orientation.coeffs()) << k;
    EXPECT_TRUE(ds->imu()[k].rpy_stddev == imu[k].rpy_stddev);
  }
  // Ground truth.
  ASSERT_EQ(ds->groundTruth().size(), written.size());
  for (std::size_t k = 0; k < written.size(); ++k) {
    EXPECT_DOUBLE_EQ(ds->groundTruth()[k].stamp, stamps[k]);
    EXPECT_TRUE(ds->groundTruth()[k].pose.matrix().isApprox(
        sim.T_map_scan(stamps[k]).matrix(), 1e-12));
  }
  fs::remove_all(dir);
}
