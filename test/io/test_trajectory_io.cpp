#include <pcl_penalty_icp/io/trajectory_io.h>

#include "io_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp::io;

namespace {

using ppi_test::errorOf;

fs::path
freshDir(const std::string& name)
{
  return ppi_test::freshTempDir("traj", name);
}

std::vector<StampedPose>
makeTrajectory()
{
  std::vector<StampedPose> poses;
  for (int i = 0; i < 20; ++i) {
    StampedPose p;
    p.stamp = 1317000000.123456 + 0.1 * i;
    p.pose.linear() = (Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ())
                       * Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
    p.pose.translation() << 0.7 * i, -0.2 * i * i, 1e-3 * i;
    poses.push_back(p);
  }
  return poses;
}

void
writeText(const fs::path& p, const std::string& text)
{
  std::ofstream(p) << text;
}

} // namespace

TEST(TrajectoryIo, TumRoundTrip)
{
  const fs::path dir = freshDir("tum");
  const auto poses = makeTrajectory();
  writeTum((dir / "t.tum").string(), poses);
  const auto back = readTum((dir / "t.tum").string());
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(back[i].stamp, poses[i].stamp);
    EXPECT_EQ(back[i].pose.translation(), poses[i].pose.translation());
    EXPECT_TRUE(back[i].pose.linear().isApprox(poses[i].pose.linear(), 1e-14));
  }
  fs::remove_all(dir);
}

TEST(TrajectoryIo, TumReadsOtherToolsOutput)
{
  const fs::path dir = freshDir("tum_ext");
  writeText(dir / "t.txt",
            "# timestamp tx ty tz qx qy qz qw\n\n"
            "1.0 1 2 3 0 0 0 1\n"
            "1.5\t1 2 3   0 0 0.7071068 0.7071068\n");
  const auto back = readTum((dir / "t.txt").string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR((back[1].pose.rotation() * Eigen::Vector3d::UnitX()).y(), 1.0, 1e-6);
  fs::remove_all(dir);
}

TEST(TrajectoryIo, KittiRoundTrip)
{
  const fs::path dir = freshDir("kitti");
  const auto poses = makeTrajectory();
  writeKittiPoses((dir / "poses.txt").string(), poses);
  const auto back = readKittiPoses((dir / "poses.txt").string());
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(back[i].translation(), poses[i].pose.translation());
    EXPECT_TRUE(back[i].linear().isApprox(poses[i].pose.linear(), 1e-14));
  }
  // Exactly 12 numbers per line, no comments.
  std::ifstream in(dir / "poses.txt");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(std::count(line.begin(), line.end(), ' '), 11);
  fs::remove_all(dir);
}

TEST(TrajectoryIo, BadFilesGiveClearErrors)
{
  const fs::path dir = freshDir("bad");
  const std::string tum = (dir / "bad.tum").string();
  writeText(tum, "1.0 1 2 3 0 0 0 1\n2.0 1 2 3 0 0 1\n");
  std::string e = errorOf([&] { readTum(tum); });
  EXPECT_NE(e.find(tum + ":2: expected 8 fields, found 7"), std::string::npos) << e;

  writeText(tum, "1.0 1 2 x 0 0 0 1\n");
  e = errorOf([&] { readTum(tum); });
  EXPECT_NE(e.find("tz 'x' is not a finite number"), std::string::npos) << e;

  writeText(tum, "1.0 1 2 3 0 0 0 2\n");
  e = errorOf([&] { readTum(tum); });
  EXPECT_NE(e.find("not unit"), std::string::npos) << e;

  writeText(tum, "2.0 1 2 3 0 0 0 1\n1.0 1 2 3 0 0 0 1\n");
  e = errorOf([&] { readTum(tum); });
  EXPECT_NE(e.find("out of order"), std::string::npos) << e;

  const std::string kitti = (dir / "bad.txt").string();
  writeText(kitti, "1 0 0 0 0 2 0 0 0 0 1 0\n");
  e = errorOf([&] { readKittiPoses(kitti); });
  EXPECT_NE(e.find(kitti + ":1: the 3x3 block is not a rotation"), std::string::npos)
      << e;

  e = errorOf([&] { readTum((dir / "none.tum").string()); });
  EXPECT_NE(e.find("none.tum: cannot open"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(TrajectoryIo, FailedWriteLeavesNothing)
{
  const fs::path dir = freshDir("fail");
  const std::string target = (dir / "missing_folder" / "t.tum").string();
  EXPECT_THROW(writeTum(target, makeTrajectory()), std::runtime_error);
  EXPECT_FALSE(fs::exists(target));
  fs::remove_all(dir);
}
