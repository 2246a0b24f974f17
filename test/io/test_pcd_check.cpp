// The checked scan readers: a malformed PCD or KITTI .bin is refused with a message
// naming the file before PCL or the mapper sees it; odd but valid files are read.
#include <pcl_penalty_icp/io/cloud_io.h>

#include "io_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp::io;
using ppi_test::errorOf;

namespace {

std::string
header(int n, const std::string& data, const std::string& sizes = "4 4 4")
{
  return "VERSION 0.7\nFIELDS x y z\nSIZE " + sizes + "\nTYPE F F F\nCOUNT 1 1 1\n"
         + "WIDTH " + std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
         + "POINTS " + std::to_string(n) + "\nDATA " + data + "\n";
}

template <typename T>
std::string
bytesOf(const std::vector<T>& v)
{
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

class PcdCheck : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    dir_ = ppi_test::freshTempDir("pcdcheck", "t");
  }
  void
  TearDown() override
  {
    fs::remove_all(dir_);
  }
  std::string
  file(const std::string& name, const std::string& bytes)
  {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
  std::string
  loadError(const std::string& path)
  {
    return errorOf([&] {
      pcl::PointCloud<pcl::PointXYZI> s;
      std::vector<float> t;
      loadScanFile(path, s, t);
    });
  }
  fs::path dir_;
};

} // namespace

TEST_F(PcdCheck, EmptyAndNonPcdFilesNameTheFile)
{
  const auto empty = file("e.pcd", "");
  EXPECT_EQ(loadError(empty), empty + ": broken PCD file: empty file (0 bytes)");
  const auto text = file("t.pcd", "hello\n");
  EXPECT_NE(loadError(text).find(text + ": broken PCD file: not a PCD file"),
            std::string::npos);
  EXPECT_NE(loadError(file("r.pcd", std::string(300, '\xfe'))).find("not a PCD"),
            std::string::npos);
}

TEST_F(PcdCheck, BinarySizeMustMatchPoints)
{
  const std::vector<float> xyz(30, 1.f);
  const auto small = file("s.pcd", header(10, "binary") + bytesOf(xyz).substr(0, 100));
  EXPECT_NE(loadError(small).find("truncated: 100 bytes"), std::string::npos);
  const auto lie = file("l.pcd", header(5, "binary") + bytesOf(xyz));
  EXPECT_NE(loadError(lie).find("POINTS does not describe the data"),
            std::string::npos);
  // Zeros after the data are the page padding of PCL's PCLPointCloud2 binary writer.
  const auto padded
      = file("p.pcd", header(10, "binary") + bytesOf(xyz) + std::string(4000, '\0'));
  pcl::PointCloud<pcl::PointXYZI> s;
  std::vector<float> t;
  loadScanPcd(padded, s, t);
  EXPECT_EQ(s.size(), 10u);
  const auto zeros_lie
      = file("z.pcd", header(5, "binary") + bytesOf(xyz) + std::string(70000, '\0'));
  EXPECT_NE(loadError(zeros_lie).find("POINTS does not describe the data"),
            std::string::npos);
}

TEST_F(PcdCheck, CompressedBombIsRefusedBeforeAllocating)
{
  const std::uint32_t sizes[2] = {1000, 3999999996u};
  const std::string words(reinterpret_cast<const char*>(sizes), 8);
  const auto bomb
      = file("b.pcd",
             header(333333333, "binary_compressed") + words + std::string(1000, '\0'));
  EXPECT_NE(loadError(bomb).find("more than LZF can expand"), std::string::npos)
      << loadError(bomb);
  const std::uint32_t lie[2] = {5000, 12};
  const auto short_data
      = file("c.pcd",
             header(1, "binary_compressed")
                 + std::string(reinterpret_cast<const char*>(lie), 8) + "abc");
  EXPECT_NE(loadError(short_data).find("says 5000 compressed bytes"),
            std::string::npos);
}

TEST_F(PcdCheck, AsciiLinesAndValuesAreCounted)
{
  EXPECT_NE(loadError(file("a.pcd", header(3, "ascii") + "1 2 3\n"))
                .find("truncated: 1 data lines, POINTS says 3"),
            std::string::npos);
  EXPECT_NE(loadError(file("b.pcd", header(1, "ascii") + "1 2\n")).find("has 2 values"),
            std::string::npos);
  EXPECT_NE(loadError(file("c.pcd", header(1, "ascii") + "1 x 3\n"))
                .find("value 'x' is not a number"),
            std::string::npos);
}

TEST_F(PcdCheck, HeaderMustBeConsistent)
{
  EXPECT_NE(loadError(file("a.pcd",
                           "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\n"
                           "HEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n"))
                .find("SIZE has 2 entries for 3 FIELDS"),
            std::string::npos);
  EXPECT_NE(
      loadError(file("b.pcd",
                     "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\n"
                     "HEIGHT 2\nPOINTS 3\nDATA ascii\n"))
          .find("POINTS 3 is not WIDTH 2 x HEIGHT 2"),
      std::string::npos);
  EXPECT_NE(loadError(file("c.pcd", header(1, "ascii", "2 4 4") + "1 2 3\n"))
                .find("field 'x' has TYPE 'F' SIZE 2"),
            std::string::npos);
}

TEST_F(PcdCheck, Float64AndIntegerFieldsAreConverted)
{
  const std::vector<double> xyz = {1.5, -2.25, 3.0, 4.0, 5.0, 6.0};
  const auto f64 = file("d.pcd", header(2, "binary", "8 8 8") + bytesOf(xyz));
  pcl::PointCloud<pcl::PointXYZI> s;
  std::vector<float> t;
  loadScanPcd(f64, s, t);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].x, 1.5f);
  EXPECT_EQ(s[0].y, -2.25f);
  EXPECT_EQ(s[1].z, 6.f);
  const auto u8 = file("u.pcd",
                       "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 1\n"
                       "TYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n"
                       "DATA ascii\n1 2 3 200\n");
  loadScanPcd(u8, s, t);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].intensity, 200.f);
}

TEST_F(PcdCheck, AbsurdCoordinatesAreRefusedNaNKept)
{
  const auto huge = file("h.pcd", header(1, "ascii") + "1e30 0 0\n");
  EXPECT_NE(loadError(huge).find(huge + ": point 0 has x = 1.0000000150474662e+30"),
            std::string::npos)
      << loadError(huge);
  // A map in UTM coordinates is a valid cloud, not a valid scan.
  const auto utm = file("m.pcd", header(1, "ascii") + "500000 5000000 300\n");
  EXPECT_NE(loadError(utm).find("beyond the plausible 10000 m"), std::string::npos);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  loadCloudPcd(utm, cloud);
  EXPECT_EQ(cloud[0].y, 5000000.f);
  const auto nan = file("n.pcd", header(2, "ascii") + "nan nan nan\n1 2 3\n");
  pcl::PointCloud<pcl::PointXYZI> s;
  std::vector<float> t;
  loadScanPcd(nan, s, t);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_FALSE(s.is_dense);
}

TEST_F(PcdCheck, KittiBinValuesMustBeFiniteAndPlausible)
{
  const std::vector<float> good = {1, 2, 3, 0.5f, -4, 5, -6, 0.1f};
  pcl::PointCloud<pcl::PointXYZI> s;
  loadKittiBin(file("g.bin", bytesOf(good)), s);
  EXPECT_EQ(s.size(), 2u);
  auto bad = good;
  bad[5] = 1e30f;
  const auto huge = file("h.bin", bytesOf(bad));
  EXPECT_NE(loadError(huge).find(huge + ": point 1 has y = "), std::string::npos)
      << loadError(huge);
  bad = good;
  bad[3] = std::nanf("");
  EXPECT_NE(
      loadError(file("n.bin", bytesOf(bad))).find("reflectance = nan, not finite"),
      std::string::npos);
  EXPECT_NE(
      loadError(file("t.bin", std::string(20, '\0'))).find("not a multiple of 16"),
      std::string::npos);
}
