// The native manifest's extrinsics: a rigid transform and a lever arm on one vehicle,
// else an error naming the manifest and the key.
#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/io/native_format.h>

#include "io_test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp::io;
using ppi_test::errorOf;

namespace {

/// An empty dataset (header rows only) with the given extrinsics.
fs::path
dataset(const std::string& T, const std::string& lever)
{
  const fs::path dir = ppi_test::freshTempDir("manifest", "x");
  std::ofstream(dir / native::kManifest)
      << "format: " << native::kFormatName << "\nversion: " << native::kFormatVersion
      << "\nextrinsics:\n  T_scan_imu: " << T << "\n  gnss_lever_arm_scan: " << lever
      << "\n";
  std::ofstream(dir / native::kScans) << native::kScansHeader << "\n";
  std::ofstream(dir / native::kGnss) << native::kGnssHeader << "\n";
  std::ofstream(dir / native::kImu) << native::kImuHeader << "\n";
  return dir;
}

std::string
openError(const std::string& T, const std::string& lever = "[0, 0, 0]")
{
  const fs::path dir = dataset(T, lever);
  const std::string e = errorOf([&] { NativeDataset::open(dir.string()); });
  fs::remove_all(dir);
  return e;
}

} // namespace

TEST(NativeManifest, RigidExtrinsicsAreRead)
{
  // 90 degrees about z, typed with four digits, and a translation.
  const fs::path dir = dataset(
      "[0.0000, -1.0000, 0, 0.5, 1.0000, 0.0000, 0, 0, 0, 0, 1, 1.2, 0, 0, 0, 1]",
      "[0.1, 0, 1.5]");
  const auto ds = NativeDataset::open(dir.string());
  EXPECT_NEAR(ds->info().extrinsics.T_scan_imu(0, 1), -1.0, 1e-12);
  EXPECT_NEAR(ds->info().extrinsics.gnss_lever_arm_scan.z(), 1.5, 1e-12);
  fs::remove_all(dir);
}

TEST(NativeManifest, NonRigidExtrinsicsNameManifestAndKey)
{
  const std::string scaled
      = openError("[2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1]");
  EXPECT_NE(scaled.find("manifest.yaml: extrinsics.T_scan_imu: the rotation part is "
                        "not a rotation"),
            std::string::npos)
      << scaled;
  EXPECT_NE(
      openError("[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1]").find("det R = -1"),
      std::string::npos);
  EXPECT_NE(openError("[1, 0.1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]")
                .find("extrinsics.T_scan_imu"),
            std::string::npos);
  EXPECT_NE(openError("[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1]")
                .find("the last row is not 0 0 0 1"),
            std::string::npos);
  EXPECT_NE(openError("[1, 0, 0, 1e6, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]")
                .find("is not on one vehicle"),
            std::string::npos);
  EXPECT_NE(openError("[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]", "[0, 0, 500]")
                .find("extrinsics.gnss_lever_arm_scan: a lever arm of 500 m"),
            std::string::npos);
}
