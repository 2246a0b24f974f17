// The penalty file reader: exactly 12 finite numbers a line, a positive definite
// covariance, errors naming file:line.
#include <pcl_penalty_icp/io/penalty_file.h>

#include "io_test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp::io;
using ppi_test::errorOf;

namespace {

std::string
write(const fs::path& dir, const std::string& text)
{
  const std::string p = (dir / "pen.txt").string();
  std::ofstream(p) << text;
  return p;
}

} // namespace

TEST(PenaltyFile, ReadsRecordsAndSkipsComments)
{
  const fs::path dir = ppi_test::freshTempDir("penalty", "ok");
  const auto p = write(dir,
                       "# q p c\n\n1 2 3  4 5 6  0.01 0.001 0 0.02 0 0.04\n"
                       "  0 0 0 0 0 0 1 0 0 1 0 1  \n");
  const auto r = readPenaltyFile(p);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].point_map, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(r[0].point_scan, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(r[0].covariance(1, 0), 0.001);
  EXPECT_EQ(r[0].covariance(2, 2), 0.04);
  EXPECT_EQ(r[1].where, p + ":4");
  fs::remove_all(dir);
}

TEST(PenaltyFile, BadLinesNameFileAndLine)
{
  const fs::path dir = ppi_test::freshTempDir("penalty", "bad");
  const std::string ok = "0 0 0 0 0 0 1 0 0 1 0 1\n";
  auto err = [&](const std::string& text) {
    const auto p = write(dir, text);
    return errorOf([&] { readPenaltyFile(p); });
  };
  const std::string p = (dir / "pen.txt").string();
  EXPECT_EQ(err(ok + "1 2 3\n").find(p + ":2: expected 12 numbers"), 0u);
  EXPECT_NE(err(ok + ok.substr(0, ok.size() - 1) + " 9\n").find("found 13 fields"),
            std::string::npos);
  EXPECT_NE(err("0 0 nan 0 0 0 1 0 0 1 0 1\n").find(":1: qz 'nan' is not a finite"),
            std::string::npos);
  EXPECT_NE(
      err("0 0 0 0 0 0 -1 0 0 1 0 1\n").find(":1: the covariance is not positive"),
      std::string::npos);
  EXPECT_NE(err("0 0 0 0 0 0 1 2 0 1 0 1\n").find("not positive definite"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              readPenaltyFile((dir / "none.txt").string());
            }).find("none.txt: cannot open"),
            std::string::npos);
  fs::remove_all(dir);
}
