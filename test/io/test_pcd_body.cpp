// The PCD body reader: files PCL writes in each of its three encodings, with fields of
// mixed types and counts, read back value for value without PCL's reader; a corrupt
// LZF stream is refused naming the file.
#include <pcl_penalty_icp/io/cloud_io.h>

#include "io_test_util.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp::io;

namespace {

enum class Encoding { Ascii, Binary, Compressed };

pcl::PCLPointField
field(const std::string& name,
      std::uint8_t type,
      std::uint32_t offset,
      std::uint32_t count)
{
  pcl::PCLPointField f;
  f.name = name;
  f.datatype = type;
  f.offset = offset;
  f.count = count;
  return f;
}

/// Points with x float32, ring uint16, y float64, extra int32[3], z float32,
/// intensity uint8, t float32: 35 bytes, unaligned on purpose.
struct Mixed
{
  pcl::PCLPointCloud2 blob;
  std::vector<float> x, z, t;
  std::vector<double> y;
  std::vector<std::uint8_t> intensity;
};

Mixed
mixedCloud(std::size_t n)
{
  using F = pcl::PCLPointField;
  Mixed m;
  m.blob.fields = {field("x", F::FLOAT32, 0, 1),
                   field("ring", F::UINT16, 4, 1),
                   field("y", F::FLOAT64, 6, 1),
                   field("extra", F::INT32, 14, 3),
                   field("z", F::FLOAT32, 26, 1),
                   field("intensity", F::UINT8, 30, 1),
                   field("t", F::FLOAT32, 31, 1)};
  m.blob.point_step = 35;
  m.blob.width = static_cast<std::uint32_t>(n);
  m.blob.height = 1;
  m.blob.row_step = m.blob.point_step * m.blob.width;
  m.blob.is_dense = true;
  m.blob.data.resize(n * m.blob.point_step);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-50.f, 50.f);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* p = m.blob.data.data() + i * m.blob.point_step;
    m.x.push_back(u(rng));
    m.y.push_back(static_cast<double>(u(rng)) / 3.0);
    m.z.push_back(u(rng));
    m.t.push_back(static_cast<float>(i) * 1e-4f);
    m.intensity.push_back(static_cast<std::uint8_t>(i % 256));
    const std::uint16_t ring = static_cast<std::uint16_t>(i % 64);
    const std::int32_t extra[3] = {-1, static_cast<std::int32_t>(i), 7};
    std::memcpy(p + 0, &m.x.back(), 4);
    std::memcpy(p + 4, &ring, 2);
    std::memcpy(p + 6, &m.y.back(), 8);
    std::memcpy(p + 14, extra, 12);
    std::memcpy(p + 26, &m.z.back(), 4);
    std::memcpy(p + 30, &m.intensity.back(), 1);
    std::memcpy(p + 31, &m.t.back(), 4);
  }
  return m;
}

class PcdBody : public ::testing::TestWithParam<Encoding>
{
protected:
  void
  SetUp() override
  {
    dir_ = ppi_test::freshTempDir("pcdbody", "t");
  }
  void
  TearDown() override
  {
    fs::remove_all(dir_);
  }
  std::string
  write(const pcl::PCLPointCloud2& blob)
  {
    const std::string p = (dir_ / "m.pcd").string();
    pcl::PCDWriter w;
    const int rc
        = GetParam() == Encoding::Ascii ? w.writeASCII(
              p, blob, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), 10)
          : GetParam() == Encoding::Binary ? w.writeBinary(p, blob)
                                           : w.writeBinaryCompressed(p, blob);
    EXPECT_EQ(rc, 0);
    return p;
  }
  fs::path dir_;
};

} // namespace

TEST_P(PcdBody, MixedFieldsReadBackValueForValue)
{
  const Mixed m = mixedCloud(1000);
  const std::string path = write(m.blob);
  pcl::PointCloud<pcl::PointXYZI> scan;
  std::vector<float> t;
  loadScanPcd(path, scan, t);
  ASSERT_EQ(scan.size(), m.x.size());
  ASSERT_EQ(t.size(), m.x.size());
  // ascii is written with 10 significant digits, enough for float32 exactly.
  for (std::size_t i = 0; i < scan.size(); ++i) {
    EXPECT_EQ(scan[i].x, m.x[i]) << i;
    EXPECT_FLOAT_EQ(scan[i].y, static_cast<float>(m.y[i])) << i;
    EXPECT_EQ(scan[i].z, m.z[i]) << i;
    EXPECT_EQ(scan[i].intensity, static_cast<float>(m.intensity[i])) << i;
    EXPECT_FLOAT_EQ(t[i], m.t[i]) << i;
  }
}

TEST_P(PcdBody, EmptyCloudReadsEmpty)
{
  Mixed m = mixedCloud(0);
  const std::string path = write(m.blob);
  pcl::PointCloud<pcl::PointXYZI> scan;
  std::vector<float> t;
  if (GetParam() == Encoding::Compressed && !fs::exists(path))
    GTEST_SKIP() << "this PCL writes no empty binary_compressed file";
  loadScanPcd(path, scan, t);
  EXPECT_TRUE(scan.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Encodings,
    PcdBody,
    ::testing::Values(Encoding::Ascii, Encoding::Binary, Encoding::Compressed),
    [](const auto& info) {
      return std::string(info.param == Encoding::Ascii    ? "ascii"
                         : info.param == Encoding::Binary ? "binary"
                                                          : "binary_compressed");
    });

TEST(PcdBodyLzf, CorruptStreamIsRefusedNamingTheFile)
{
  const fs::path dir = ppi_test::freshTempDir("pcdlzf", "t");
  const std::string path = (dir / "c.pcd").string();
  ASSERT_EQ(pcl::PCDWriter().writeBinaryCompressed(path, mixedCloud(500).blob), 0);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto data = bytes.find("DATA binary_compressed\n");
  ASSERT_NE(data, std::string::npos);
  // The stream's first byte becomes a back reference before any output: invalid LZF.
  bytes[data + 23 + 8] = static_cast<char>(0xE0);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  const std::string err = ppi_test::errorOf([&] {
    pcl::PointCloud<pcl::PointXYZI> s;
    std::vector<float> t;
    loadScanPcd(path, s, t);
  });
  EXPECT_NE(err.find(path), std::string::npos) << err;
  EXPECT_NE(err.find("LZF"), std::string::npos) << err;
  fs::remove_all(dir);
}

TEST(PcdBodyTime, TimeFieldsByDriverNamesIntegralOnesInNanoseconds)
{
  const fs::path dir = ppi_test::freshTempDir("pcdtime", "t");
  auto write = [&](const std::string& name,
                   const std::string& field,
                   char type,
                   const std::string& value) {
    const std::string p = (dir / name).string();
    std::ofstream(p) << "VERSION 0.7\nFIELDS x y z " << field << "\nSIZE 4 4 4 4\n"
                     << "TYPE F F F " << type << "\nCOUNT 1 1 1 1\nWIDTH 1\nHEIGHT 1\n"
                     << "POINTS 1\nDATA ascii\n1 2 3 " << value << "\n";
    return p;
  };
  pcl::PointCloud<pcl::PointXYZI> s;
  std::vector<float> t;
  loadScanPcd(write("a.pcd", "time", 'F', "0.025"), s, t);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_FLOAT_EQ(t[0], 0.025f);
  loadScanPcd(write("b.pcd", "t", 'U', "25000000"), s, t); // Ouster: uint32 ns
  ASSERT_EQ(t.size(), 1u);
  EXPECT_FLOAT_EQ(t[0], 0.025f);
  loadScanPcd(write("c.pcd", "ring", 'U', "7"), s, t);
  EXPECT_TRUE(t.empty());
  // An ascii value beyond its integer type is clamped, not undefined.
  loadScanPcd(write("d.pcd", "intensity", 'I', "1e12"), s, t);
  EXPECT_EQ(s[0].intensity, static_cast<float>(2147483647));
  fs::remove_all(dir);
}
