#include <pcl_penalty_icp/io/enu.h>
#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/io/native_dataset_writer.h>

#include "io_test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp::io;

namespace {

using ppi_test::errorOf;

fs::path
freshDir(const std::string& name)
{
  const fs::path dir
      = fs::temp_directory_path()
        / ("ppi_native_" + name + "_" + std::to_string(std::random_device{}()));
  fs::remove_all(dir);
  return dir;
}

pcl::PointCloud<pcl::PointXYZI>
makeScan(int n, float offset)
{
  pcl::PointCloud<pcl::PointXYZI> c;
  for (int i = 0; i < n; ++i) {
    pcl::PointXYZI p;
    p.x = offset + 0.1f * i;
    p.y = -0.37f * i;
    p.z = 1.0f / (i + 1);
    p.intensity = static_cast<float>(i % 7);
    c.push_back(p);
  }
  return c;
}

NativeDatasetContent
makeContent()
{
  NativeDatasetContent c;
  c.name = "unit";
  c.preset = "forest_small";
  c.seed = 18446744073709551557ull;
  c.extrinsics.T_scan_imu.linear()
      = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.5, 1).normalized())
            .toRotationMatrix();
  c.extrinsics.T_scan_imu.translation() << 0.1, -0.2, 0.30000000000000004;
  c.extrinsics.gnss_lever_arm_scan << 0.0, 0.25, 1.1;
  c.enu_origin_lat_lon_alt = Eigen::Vector3d(46.8123456789, -71.2034567891, 55.5);
  c.sensor["lidar"] = "VLP-16 like, 10 Hz";
  c.sensor["gnss"] = "RTK, 5 Hz";
  for (int i = 0; i < 6; ++i) {
    GnssFix f;
    f.stamp = 100.0 + 0.2 * i;
    f.position_enu << 1.0 * i, 0.5 * i, 0.01 * i;
    f.covariance << 0.04, 0.001, 0, 0.001, 0.05, 0.002, 0, 0.002, 0.09;
    f.status = i == 1 ? GnssStatus::NoFix : GnssStatus::Fixed;
    c.gnss.push_back(f);
  }
  for (int i = 0; i < 12; ++i) {
    ImuSample s;
    s.stamp = 100.0 + 0.1 * i;
    s.orientation
        = Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * i, Eigen::Vector3d::UnitZ()));
    s.rpy_stddev << 0.001, 0.002, 0.03;
    c.imu.push_back(s);
  }
  for (int i = 0; i < 3; ++i) {
    StampedPose p;
    p.stamp = 100.0 + 0.1 * i;
    p.pose.translation() << 1.0 * i, 2.0, 0.1;
    p.pose.linear()
        = Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    c.ground_truth.push_back(p);
  }
  return c;
}

/// Writes a 3-scan dataset: scan 0 with per-point times, scan 1 without, scan 2 empty.
void
writeDataset(const fs::path& dir)
{
  NativeDatasetWriter w(dir.string());
  const auto s0 = makeScan(50, 0.f);
  std::vector<float> t0(50);
  for (int i = 0; i < 50; ++i)
    t0[i] = 0.002f * i;
  w.addScan(100.0, s0, t0);
  w.addScan(100.1, makeScan(20, 5.f));
  w.addScan(100.2, pcl::PointCloud<pcl::PointXYZI>());
  w.finish(makeContent());
}

void
replaceLine(const fs::path& file, int content_row, const std::string& text)
{
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
    lines.push_back(l);
  in.close();
  int row = -1;
  std::ofstream out(file, std::ios::trunc);
  for (const auto& l : lines) {
    if (!l.empty() && l[0] != '#')
      ++row;
    out << ((row == content_row && !l.empty() && l[0] != '#') ? text : l) << "\n";
  }
}

} // namespace

TEST(NativeDataset, RoundTripIsIdentical)
{
  const fs::path dir = freshDir("roundtrip");
  writeDataset(dir);
  ASSERT_TRUE(NativeDataset::looksLike(dir.string()));
  const auto ds = NativeDataset::open(dir.string());
  const auto expected = makeContent();

  EXPECT_EQ(ds->size(), 3u);
  EXPECT_EQ(ds->name(), "unit");
  EXPECT_EQ(ds->preset(), "forest_small");
  EXPECT_EQ(ds->seed(), expected.seed);
  EXPECT_EQ(ds->sensor(), expected.sensor);
  EXPECT_EQ(ds->info().num_gnss, 6u);
  EXPECT_EQ(ds->info().num_imu, 12u);
  EXPECT_DOUBLE_EQ(ds->info().first_stamp, 100.0);
  EXPECT_DOUBLE_EQ(ds->info().last_stamp, 100.2);
  EXPECT_TRUE(
      ds->info().extrinsics.T_scan_imu.isApprox(expected.extrinsics.T_scan_imu, 1e-15));
  EXPECT_EQ(ds->info().extrinsics.gnss_lever_arm_scan,
            expected.extrinsics.gnss_lever_arm_scan);
  ASSERT_TRUE(ds->info().enu_origin_lat_lon_alt);
  EXPECT_EQ(*ds->info().enu_origin_lat_lon_alt, *expected.enu_origin_lat_lon_alt);

  ASSERT_EQ(ds->gnss().size(), expected.gnss.size());
  for (std::size_t i = 0; i < expected.gnss.size(); ++i) {
    EXPECT_EQ(ds->gnss()[i].stamp, expected.gnss[i].stamp);
    EXPECT_EQ(ds->gnss()[i].position_enu, expected.gnss[i].position_enu);
    EXPECT_EQ(ds->gnss()[i].covariance, expected.gnss[i].covariance);
    EXPECT_EQ(ds->gnss()[i].status, expected.gnss[i].status);
    if (expected.gnss[i].status != GnssStatus::NoFix) {
      ASSERT_TRUE(ds->gnss()[i].lat_lon_alt);
      EnuConverter enu(*expected.enu_origin_lat_lon_alt);
      EXPECT_LT((enu.toEnu(*ds->gnss()[i].lat_lon_alt) - expected.gnss[i].position_enu)
                    .norm(),
                1e-6);
    }
  }
  ASSERT_EQ(ds->imu().size(), expected.imu.size());
  for (std::size_t i = 0; i < expected.imu.size(); ++i) {
    EXPECT_EQ(ds->imu()[i].stamp, expected.imu[i].stamp);
    EXPECT_TRUE(ds->imu()[i].orientation.coeffs().isApprox(
        expected.imu[i].orientation.coeffs(), 1e-15));
    EXPECT_EQ(ds->imu()[i].rpy_stddev, expected.imu[i].rpy_stddev);
  }
  ASSERT_EQ(ds->groundTruth().size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(ds->groundTruth()[i].stamp, expected.ground_truth[i].stamp);
    EXPECT_TRUE(
        ds->groundTruth()[i].pose.isApprox(expected.ground_truth[i].pose, 1e-14));
  }

  const Frame f0 = ds->frame(0);
  const auto s0 = makeScan(50, 0.f);
  ASSERT_EQ(f0.scan->size(), 50u);
  ASSERT_EQ(f0.point_time.size(), 50u);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ((*f0.scan)[i].x, s0[i].x);
    EXPECT_EQ((*f0.scan)[i].y, s0[i].y);
    EXPECT_EQ((*f0.scan)[i].z, s0[i].z);
    EXPECT_EQ((*f0.scan)[i].intensity, s0[i].intensity);
    EXPECT_EQ(f0.point_time[i], 0.002f * i);
  }
  EXPECT_EQ(f0.index, 0u);
  EXPECT_EQ(f0.stamp, 100.0);
  ASSERT_TRUE(f0.gnss);
  EXPECT_EQ(f0.gnss->stamp, 100.0);
  ASSERT_TRUE(f0.imu);
  EXPECT_TRUE(f0.imu->orientation.isApprox(expected.imu[0].orientation));

  // Scan 1 at 100.1: 100.2 is NoFix, so the valid fixes around it (100.0, 100.4) are
  // 0.3 s apart, too far to interpolate, and 100.0 alone is too old: no fix.
  const Frame f1 = ds->frame(1);
  EXPECT_EQ(f1.scan->size(), 20u);
  EXPECT_TRUE(f1.point_time.empty());
  EXPECT_FALSE(f1.gnss);
  ASSERT_TRUE(f1.imu);
  EXPECT_NEAR(Eigen::AngleAxisd(f1.imu->orientation).angle(), 0.05, 1e-9);

  const Frame f2 = ds->frame(2);
  EXPECT_TRUE(f2.scan->empty());
  EXPECT_THROW(ds->frame(3), std::out_of_range);
  fs::remove_all(dir);
}

TEST(NativeDataset, UnfinishedDatasetHasNoManifest)
{
  const fs::path dir = freshDir("unfinished");
  {
    NativeDatasetWriter w(dir.string());
    w.addScan(1.0, makeScan(5, 0.f));
  }
  EXPECT_FALSE(NativeDataset::looksLike(dir.string()));
  const std::string e = errorOf([&] { NativeDataset::open(dir.string()); });
  EXPECT_NE(e.find("manifest.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(NativeDataset, WriterRejectsBadInputWithoutWriting)
{
  const fs::path dir = freshDir("writer_bad");
  NativeDatasetWriter w(dir.string());
  w.addScan(1.0, makeScan(5, 0.f));
  EXPECT_THROW(w.addScan(1.0, makeScan(5, 0.f)), std::runtime_error);
  const std::string e = errorOf([&] { w.addScan(2.0, makeScan(5, 0.f), {0.f, 1.f}); });
  EXPECT_NE(e.find("2 point times for 5 points"), std::string::npos) << e;
  EXPECT_FALSE(fs::exists(dir / "scans" / "000001.pcd"));
  for (const auto& entry : fs::directory_iterator(dir / "scans"))
    EXPECT_EQ(entry.path().filename(), "000000.pcd") << "leftover " << entry.path();

  auto content = makeContent();
  content.ground_truth.resize(1);
  content.imu[3].stamp = content.imu[2].stamp; // out of order
  EXPECT_THROW(w.finish(content), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "manifest.yaml"));
  EXPECT_FALSE(fs::exists(dir / "imu.csv"));
  fs::remove_all(dir);
}

struct BadInput
{
  std::string file;   ///< relative to the dataset folder
  int row;            ///< content row to replace
  std::string text;   ///< replacement
  std::string expect; ///< substring of the error
};

class NativeDatasetBadInput : public ::testing::TestWithParam<BadInput>
{
};

TEST_P(NativeDatasetBadInput, ClearErrorNamingFile)
{
  const BadInput& b = GetParam();
  const fs::path dir = freshDir("bad");
  writeDataset(dir);
  replaceLine(dir / b.file, b.row, b.text);
  const std::string e = errorOf([&] { NativeDataset::open(dir.string()); });
  EXPECT_NE(e.find(b.file), std::string::npos) << e;
  EXPECT_NE(e.find(b.expect), std::string::npos) << e;
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Files,
    NativeDatasetBadInput,
    ::testing::Values(
        BadInput{"gnss.csv", 2, "100.4,1,2,3,0.1,0", "expected 11 fields, found 6"},
        BadInput{
            "gnss.csv", 2, "100.4,1,2,3,0.1,0,0,0.1,0,abc,2", "'abc' is not a finite"},
        BadInput{"gnss.csv", 2, "100.4,1,2,3,0.1,0,0,0.1,0,0.1,7", "status 7"},
        BadInput{"gnss.csv", 3, "100.1,1,2,3,0.1,0,0,0.1,0,0.1,2", "out of order"},
        BadInput{"imu.csv", 0, "100,2,0,0,0,0.1,0.1,0.1", "not unit"},
        BadInput{"imu.csv", 4, "100.4,1,0,0", "expected 8 fields"},
        BadInput{"scans.csv", 1, "1,99.0,scans/000001.pcd", "out of order"},
        BadInput{"scans.csv", 1, "1,100.1,scans/nope.pcd", "is missing"},
        BadInput{"scans.csv", 1, "1,nan,scans/000001.pcd", "is not a finite"},
        BadInput{"groundtruth.tum", 1, "100.1 0 0 0 0 0", "expected 8 fields"},
        BadInput{"manifest.yaml", 1, "format: [unclosed", "manifest.yaml"}));

TEST(NativeDataset, TruncatedStreamContradictsManifestCounts)
{
  const fs::path dir = freshDir("counts");
  writeDataset(dir);
  replaceLine(dir / "imu.csv", 11, "# removed");
  const std::string e = errorOf([&] { NativeDataset::open(dir.string()); });
  EXPECT_NE(e.find("imu.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("counts.imu = 12"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(NativeDataset, BrokenPcdIsReportedByFrame)
{
  const fs::path dir = freshDir("pcd");
  writeDataset(dir);
  const auto ds = NativeDataset::open(dir.string());
  const fs::path pcd = dir / "scans" / "000001.pcd";
  {
    std::ofstream out(pcd, std::ios::trunc);
    out << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4\nWIDTH banana\n";
  }
  std::string e = errorOf([&] { ds->frame(1); });
  EXPECT_NE(e.find(pcd.string()), std::string::npos) << e;
  EXPECT_NE(e.find("broken PCD"), std::string::npos) << e;

  // Binary data cut short.
  const fs::path pcd0 = dir / "scans" / "000000.pcd";
  const auto size = fs::file_size(pcd0);
  fs::resize_file(pcd0, size - 100);
  e = errorOf([&] { ds->frame(0); });
  EXPECT_NE(e.find(pcd0.string()), std::string::npos) << e;
  fs::remove_all(dir);
}
