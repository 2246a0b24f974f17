#include <pcl_penalty_icp/io/cloud_io.h>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include "io_test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp::io;

namespace {

fs::path
freshDir(const std::string& name)
{
  return ppi_test::freshTempDir("cloud", name);
}

pcl::PointCloud<pcl::PointXYZINormal>
makeNormals(int n)
{
  pcl::PointCloud<pcl::PointXYZINormal> c;
  for (int i = 0; i < n; ++i) {
    pcl::PointXYZINormal p;
    p.x = 0.5f * i;
    p.y = 1.0f - i;
    p.z = 0.25f;
    p.intensity = 3.0f * i;
    Eigen::Vector3f nrm = Eigen::Vector3f(1.0f, 0.1f * i, 0.5f).normalized();
    p.normal_x = nrm.x();
    p.normal_y = nrm.y();
    p.normal_z = nrm.z();
    p.curvature = 0.01f * i;
    c.push_back(p);
  }
  return c;
}

std::string
firstLines(const fs::path& p, int n)
{
  std::ifstream in(p, std::ios::binary);
  std::string all, line;
  for (int i = 0; i < n && std::getline(in, line); ++i)
    all += line + "\n";
  return all;
}

} // namespace

TEST(CloudIo, PcdWithNormalsRoundTrip)
{
  const fs::path dir = freshDir("pcd");
  const auto cloud = makeNormals(30);
  const std::string path = (dir / "map.pcd").string();
  savePcdBinary(path, cloud);
  EXPECT_NE(firstLines(path, 12).find("DATA binary"), std::string::npos);
  EXPECT_NE(firstLines(path, 12).find("normal_x normal_y normal_z"), std::string::npos);
  pcl::PointCloud<pcl::PointXYZINormal> back;
  ASSERT_EQ(pcl::io::loadPCDFile(path, back), 0);
  ASSERT_EQ(back.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_EQ(back[i].getVector3fMap(), cloud[i].getVector3fMap());
    EXPECT_EQ(back[i].getNormalVector3fMap(), cloud[i].getNormalVector3fMap());
    EXPECT_EQ(back[i].intensity, cloud[i].intensity);
    EXPECT_EQ(back[i].curvature, cloud[i].curvature);
  }
  pcl::PointCloud<pcl::PointNormal> pn;
  pcl::copyPointCloud(cloud, pn);
  savePcdBinary((dir / "pn.pcd").string(), pn);
  pcl::PointCloud<pcl::PointNormal> pn_back;
  ASSERT_EQ(pcl::io::loadPCDFile((dir / "pn.pcd").string(), pn_back), 0);
  EXPECT_EQ(pn_back[7].normal_y, pn[7].normal_y);
  fs::remove_all(dir);
}

TEST(CloudIo, PlyBinaryRoundTrip)
{
  const fs::path dir = freshDir("ply");
  const auto cloud = makeNormals(25);
  const std::string path = (dir / "map.ply").string();
  savePlyBinary(path, cloud);
  const std::string header = firstLines(path, 3);
  EXPECT_NE(header.find("ply"), std::string::npos);
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos)
      << header;
  pcl::PointCloud<pcl::PointXYZINormal> back;
  ASSERT_EQ(pcl::io::loadPLYFile(path, back), 0);
  ASSERT_EQ(back.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_EQ(back[i].getVector3fMap(), cloud[i].getVector3fMap());
    EXPECT_EQ(back[i].getNormalVector3fMap(), cloud[i].getNormalVector3fMap());
  }
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::copyPointCloud(cloud, xyz);
  savePlyBinary((dir / "xyz.ply").string(), xyz);
  EXPECT_TRUE(fs::exists(dir / "xyz.ply"));
  fs::remove_all(dir);
}

TEST(CloudIo, EmptyCloudIsRejectedAndNothingWritten)
{
  const fs::path dir = freshDir("empty");
  pcl::PointCloud<pcl::PointXYZ> empty;
  EXPECT_THROW(savePcdBinary((dir / "e.pcd").string(), empty), std::runtime_error);
  EXPECT_THROW(savePlyBinary((dir / "e.ply").string(), empty), std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(CloudIo, ScanPcdKeepsPointTime)
{
  const fs::path dir = freshDir("scan");
  pcl::PointCloud<pcl::PointXYZI> scan;
  std::vector<float> t;
  for (int i = 0; i < 10; ++i) {
    pcl::PointXYZI p;
    p.x = i;
    p.y = 2.f * i;
    p.z = -i;
    p.intensity = 0.5f * i;
    scan.push_back(p);
    t.push_back(-0.05f + 0.01f * i);
  }
  const std::string path = (dir / "s.pcd").string();
  saveScanPcd(path, scan, t);
  EXPECT_NE(firstLines(path, 4).find("FIELDS x y z intensity t"), std::string::npos);
  pcl::PointCloud<pcl::PointXYZI> back;
  std::vector<float> back_t;
  loadScanPcd(path, back, back_t);
  ASSERT_EQ(back.size(), 10u);
  EXPECT_EQ(back_t, t);
  EXPECT_EQ(back[9].intensity, 4.5f);
  fs::remove_all(dir);
}

TEST(CloudIo, LoadsPcdWithoutIntensity)
{
  const fs::path dir = freshDir("xyz");
  pcl::PointCloud<pcl::PointXYZ> xyz;
  xyz.push_back(pcl::PointXYZ(1, 2, 3));
  savePcdBinary((dir / "xyz.pcd").string(), xyz);
  pcl::PointCloud<pcl::PointXYZI> back;
  std::vector<float> t;
  loadScanPcd((dir / "xyz.pcd").string(), back, t);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].z, 3.f);
  EXPECT_EQ(back[0].intensity, 0.f);
  EXPECT_TRUE(t.empty());
  fs::remove_all(dir);
}

TEST(CloudIo, BrokenPcdNamesTheFile)
{
  const fs::path dir = freshDir("broken");
  const std::string path = (dir / "b.pcd").string();
  std::ofstream(path)
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA nonsense\n";
  pcl::PointCloud<pcl::PointXYZI> c;
  std::vector<float> t;
  try {
    loadScanPcd(path, c, t);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": broken PCD"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(loadScanPcd((dir / "none.pcd").string(), c, t), std::runtime_error);
  fs::remove_all(dir);
}
