// The run's safety nets: sanity warnings, the output folder that replaces --out as a
// whole, and MapperConfig's bounds.
#include <pcl_penalty_icp/mapper/mapper_config.h>
#include <pcl_penalty_icp/mapper/output_folder.h>
#include <pcl_penalty_icp/mapper/sanity_checks.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace pcl_penalty_icp;
using namespace pcl_penalty_icp::mapper;
namespace fs = std::filesystem;

namespace {

io::Frame
frameWith(
    std::size_t index, double stamp, std::size_t finite, std::size_t nan, float far = 0)
{
  io::Frame f;
  f.index = index;
  f.stamp = stamp;
  f.scan = pcl::make_shared<pcl::PointCloud<pcl::PointXYZI>>();
  for (std::size_t i = 0; i < finite; ++i) {
    pcl::PointXYZI p;
    p.x = 5.0f + 0.01f * i;
    p.y = p.z = 1.0f;
    f.scan->push_back(p);
  }
  for (std::size_t i = 0; i < nan; ++i) {
    pcl::PointXYZI p;
    p.x = p.y = p.z = std::nanf("");
    f.scan->push_back(p);
  }
  if (far > 0) {
    pcl::PointXYZI p;
    p.x = far;
    p.y = p.z = 0.0f;
    f.scan->push_back(p);
  }
  return f;
}

bool
mentions(const std::vector<std::string>& warnings, const std::string& text)
{
  for (const auto& w : warnings)
    if (w.find(text) != std::string::npos)
      return true;
  return false;
}

std::vector<io::GnssFix>
fixes(double t0, double t1, double speed)
{
  std::vector<io::GnssFix> g;
  for (double t = t0; t <= t1; t += 1.0) {
    io::GnssFix f;
    f.stamp = t;
    f.position_enu = Eigen::Vector3d(speed * (t - t0), 0, 0);
    f.covariance = 0.0004 * Eigen::Matrix3d::Identity();
    g.push_back(f);
  }
  return g;
}

std::vector<io::StampedPose>
moving(double t0, double t1, double speed)
{
  std::vector<io::StampedPose> tr;
  for (double t = t0; t <= t1; t += 1.0) {
    io::StampedPose p;
    p.stamp = t;
    p.pose.translation() = Eigen::Vector3d(speed * (t - t0), 0, 0);
    tr.push_back(p);
  }
  return tr;
}

} // namespace

TEST(SanityChecks, PlausibleInputGivesNoWarning)
{
  SanityChecks c(io::Extrinsics{});
  for (std::size_t i = 0; i < 10; ++i)
    c.observe(frameWith(i, 100.0 + i, 100, 5));
  EXPECT_TRUE(c.finish(fixes(100, 109, 2), {}, moving(100, 109, 2)).empty());
}

TEST(SanityChecks, MostlyNonFiniteScan)
{
  SanityChecks c(io::Extrinsics{});
  c.observe(frameWith(3, 1.0, 5, 95));
  EXPECT_TRUE(mentions(c.finish({}, {}, {}), "non-finite points (first: scan 3"));
}

TEST(SanityChecks, PointsFarBeyondAnySensorRange)
{
  SanityChecks c(io::Extrinsics{});
  c.observe(frameWith(7, 1.0, 100, 0, 1e30f));
  EXPECT_TRUE(
      mentions(c.finish({}, {}, {}), "beyond 1000 m of the sensor (first: scan 7"));
}

TEST(SanityChecks, ExtrinsicsThatAreNotARotation)
{
  io::Extrinsics e;
  e.T_scan_imu.linear() = 2.0 * Eigen::Matrix3d::Identity();
  SanityChecks c(e);
  EXPECT_TRUE(mentions(c.finish({}, {}, {}), "T_scan_imu is not a rotation"));
}

TEST(SanityChecks, ImuOrientationThatIsNotARotation)
{
  SanityChecks c(io::Extrinsics{});
  io::Frame f = frameWith(2, 1.0, 10, 0);
  io::ImuSample s;
  s.orientation = Eigen::Quaterniond(2.0, 0, 0, 0);
  f.imu = s;
  c.observe(f);
  const auto w = c.finish({}, {s}, {});
  EXPECT_TRUE(
      mentions(w, "IMU orientation that is not a rotation (|q| != 1; first: scan 2"));
  EXPECT_TRUE(mentions(w, "1 of 1 IMU samples"));
}

TEST(SanityChecks, GnssClockNotOverlappingTheScans)
{
  SanityChecks c(io::Extrinsics{});
  for (std::size_t i = 0; i < 5; ++i)
    c.observe(frameWith(i, 1000.0 + i, 10, 0));
  EXPECT_TRUE(mentions(c.finish(fixes(0, 10, 1), {}, {}), "GNSS clock"));
}

TEST(SanityChecks, GnssThatStandsStillWhileTheScansMove)
{
  SanityChecks c(io::Extrinsics{});
  for (std::size_t i = 0; i < 20; ++i)
    c.observe(frameWith(i, 100.0 + i, 10, 0));
  EXPECT_TRUE(mentions(c.finish(fixes(100, 119, 0), {}, moving(100, 119, 2)),
                       "while the registered trajectory moves"));
}

class OutputFolderTest : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    root = fs::temp_directory_path()
           / ("ppi_output_folder_" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
  }
  void
  TearDown() override
  {
    fs::remove_all(root);
  }
  static void
  touch(const fs::path& p)
  {
    std::ofstream(p) << "x";
  }
  fs::path root;
  std::ostringstream log;
};

TEST_F(OutputFolderTest, CommitReplacesTheOldSetAsAWhole)
{
  fs::create_directories(root / "out");
  touch(root / "out" / "map.pcd");
  touch(root / "out" / "summary.txt");
  {
    OutputFolder f((root / "out").string(), "", log);
    touch(fs::path(f.path()) / "summary.txt");
    f.commit();
  }
  EXPECT_TRUE(fs::exists(root / "out" / "summary.txt"));
  EXPECT_FALSE(fs::exists(root / "out" / "map.pcd"));
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator()), 1);
}

TEST_F(OutputFolderTest, WithoutCommitTheOldSetStays)
{
  fs::create_directories(root / "out");
  touch(root / "out" / "map.pcd");
  {
    OutputFolder f((root / "out").string(), "", log);
    touch(fs::path(f.path()) / "summary.txt");
  }
  EXPECT_TRUE(fs::exists(root / "out" / "map.pcd"));
  EXPECT_FALSE(fs::exists(root / "out" / "summary.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator()), 1);
}

TEST_F(OutputFolderTest, RefusesTheDatasetAndFoldersInsideIt)
{
  fs::create_directories(root / "data");
  for (const fs::path& out : {root / "data", root / "data" / "run", root})
    EXPECT_THROW(OutputFolder(out.string(), (root / "data").string(), log),
                 std::runtime_error)
        << out;
}

TEST_F(OutputFolderTest, RemovesWhatKilledRunsLeft)
{
  fs::create_directories(root / "out");
  fs::create_directories(root / "out.tmp-2147483646");
  touch(root / "out" / ".map.pcd.tmp2147483646_1");
  OutputFolder f((root / "out").string(), "", log);
  EXPECT_FALSE(fs::exists(root / "out.tmp-2147483646"));
  EXPECT_FALSE(fs::exists(root / "out" / ".map.pcd.tmp2147483646_1"));
  EXPECT_NE(log.str().find("out.tmp-2147483646"), std::string::npos);
}

TEST(MapperConfigBounds, AbsurdGaussianKIsRefusedByName)
{
  MapperConfig c;
  c.map.gaussian_k = 100000000;
  try {
    c.validate();
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gaussian_k must be in [3, 1000]"),
              std::string::npos)
        << e.what();
  }
  c = MapperConfig();
  c.map.r_max = std::nan("");
  EXPECT_THROW(c.validate(), std::invalid_argument);
  EXPECT_NO_THROW(MapperConfig().validate());
}
