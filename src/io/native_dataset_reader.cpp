#include <pcl_penalty_icp/io/enu.h>
#include <pcl_penalty_icp/io/frame_sync.h>
#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/io/native_format.h>

#include "native_csv.h"
#include "text_table.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace pcl_penalty_icp {
namespace io {

using detail::at;
using detail::parseDouble;
using detail::parseInt;

namespace {

/// Reads a fixed-length numeric YAML sequence; throws naming the manifest and key.
std::vector<double>
readVector(const YAML::Node& node, std::size_t n, const std::string& where)
{
  if (!node.IsSequence() || node.size() != n)
    throw std::runtime_error(where + ": expected a list of " + std::to_string(n)
                             + " numbers");
  std::vector<double> v;
  for (const auto& e : node) {
    const double x = e.as<double>();
    if (!std::isfinite(x))
      throw std::runtime_error(where + ": value is not finite");
    v.push_back(x);
  }
  return v;
}

/// Sensors on one vehicle sit within this distance of each other (m).
constexpr double kMaxExtrinsicOffset = 100.0;
/// How far R^T R may be from I, and det R from 1 (as for a KITTI calibration): a
/// matrix typed with four digits passes, a scaled or sheared one does not.
constexpr double kRotationTolerance = 1e-3;

/// A rigid transform: rotation part orthonormal with det +1, last row 0 0 0 1, a
/// translation within kMaxExtrinsicOffset; throws naming `key`.
void
checkRigid(const Eigen::Matrix4d& T, const std::string& key)
{
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  const double det = R.determinant();
  if (!(ortho <= kRotationTolerance) || !(std::abs(det - 1.0) <= kRotationTolerance))
    throw std::runtime_error(
        key + ": the rotation part is not a rotation (|R^T R - I| = "
        + std::to_string(ortho) + ", det R = " + std::to_string(det) + ")");
  if (!((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() <= kRotationTolerance))
    throw std::runtime_error(key + ": the last row is not 0 0 0 1");
  if (T.topRightCorner<3, 1>().norm() > kMaxExtrinsicOffset)
    throw std::runtime_error(key + ": a translation of "
                             + detail::formatDouble(T.topRightCorner<3, 1>().norm())
                             + " m is not on one vehicle (limit "
                             + detail::formatDouble(kMaxExtrinsicOffset) + " m)");
}

void
checkCount(const YAML::Node& counts,
           const char* key,
           std::size_t actual,
           const std::string& manifest,
           const std::string& file)
{
  if (!counts || !counts[key])
    return;
  const auto expected = counts[key].as<std::size_t>();
  if (expected != actual)
    throw std::runtime_error(file + ": has " + std::to_string(actual) + " records but "
                             + manifest + " says counts." + key + " = "
                             + std::to_string(expected) + " (truncated dataset?)");
}

} // namespace

bool
NativeDataset::looksLike(const std::string& dir)
{
  std::error_code ec;
  return fs::is_regular_file(fs::path(dir) / native::kManifest, ec);
}

NativeDataset::Ptr
NativeDataset::open(const std::string& dir_str)
{
  const fs::path dir(dir_str);
  const std::string manifest = (dir / native::kManifest).string();
  if (!fs::is_directory(dir))
    throw std::runtime_error(dir_str + ": not a folder");
  if (!fs::is_regular_file(manifest))
    throw std::runtime_error(manifest
                             + ": missing (not a pcl_penalty_icp dataset, or "
                               "an unfinished one)");
  Ptr ds(new NativeDataset);
  YAML::Node m;
  try {
    m = YAML::LoadFile(manifest);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(manifest + ": malformed YAML: " + e.what());
  }
  try {
    if (!m.IsMap() || !m["format"]
        || m["format"].as<std::string>() != native::kFormatName)
      throw std::runtime_error(std::string("'format' is not ") + native::kFormatName);
    const int version = m["version"] ? m["version"].as<int>() : -1;
    if (version != native::kFormatVersion)
      throw std::runtime_error("unsupported version " + std::to_string(version)
                               + " (this reader reads "
                               + std::to_string(native::kFormatVersion) + ")");
    ds->name_ = m["name"] ? m["name"].as<std::string>() : std::string();
    ds->preset_ = m["preset"] ? m["preset"].as<std::string>() : std::string();
    ds->seed_ = m["seed"] ? m["seed"].as<std::uint64_t>() : 0;
    if (const auto ex = m["extrinsics"]) {
      if (ex["T_scan_imu"]) {
        const auto v = readVector(ex["T_scan_imu"], 16, "extrinsics.T_scan_imu");
        Eigen::Matrix4d T;
        for (int k = 0; k < 16; ++k)
          T(k / 4, k % 4) = v[k];
        checkRigid(T, "extrinsics.T_scan_imu");
        ds->info_.extrinsics.T_scan_imu.matrix() = T;
      }
      if (ex["gnss_lever_arm_scan"]) {
        const auto v = readVector(
            ex["gnss_lever_arm_scan"], 3, "extrinsics.gnss_lever_arm_scan");
        ds->info_.extrinsics.gnss_lever_arm_scan << v[0], v[1], v[2];
        if (ds->info_.extrinsics.gnss_lever_arm_scan.norm() > kMaxExtrinsicOffset)
          throw std::runtime_error(
              "extrinsics.gnss_lever_arm_scan: a lever arm of "
              + detail::formatDouble(ds->info_.extrinsics.gnss_lever_arm_scan.norm())
              + " m is not on one vehicle (limit "
              + detail::formatDouble(kMaxExtrinsicOffset) + " m)");
      }
    }
    if (m["enu_origin"]) {
      const auto v = readVector(m["enu_origin"], 3, "enu_origin");
      ds->info_.enu_origin_lat_lon_alt = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    if (m["imu_heading"])
      ds->info_.imu_heading
          = parseHeadingReference(m["imu_heading"].as<std::string>(), "imu_heading");
    if (const auto sw = m["sweep"]) {
      // Optional: how the points of a sweep are timed when the scans have no t field.
      if (!sw.IsMap() || !sw["stamp"])
        throw std::runtime_error("'sweep' must be a map with at least 'stamp'");
      SweepTiming& t = ds->info_.sweep;
      try {
        t.stamp = parseSweepStamp(sw["stamp"].as<std::string>());
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(std::string("sweep.stamp: ") + e.what());
      }
      if (sw["clockwise"])
        t.clockwise = sw["clockwise"].as<bool>();
      if (sw["period"])
        t.period = sw["period"].as<double>();
      if (sw["start_azimuth_deg"])
        t.start_azimuth = sw["start_azimuth_deg"].as<double>() * M_PI / 180.0;
      if (!(t.period > 0.0 && t.period <= 10.0))
        throw std::runtime_error("sweep.period must lie in (0, 10] s (got "
                                 + detail::formatDouble(t.period) + ")");
      if (!std::isfinite(t.start_azimuth))
        throw std::runtime_error("sweep.start_azimuth_deg must be finite");
    }
    if (m["sensor"]) {
      if (!m["sensor"].IsMap())
        throw std::runtime_error("'sensor' is not a map");
      for (const auto& kv : m["sensor"])
        ds->sensor_[kv.first.as<std::string>()] = kv.second.as<std::string>();
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(manifest + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(manifest + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(manifest + ": " + e.what());
  }

  // scans.csv
  const std::string scans_csv = (dir / native::kScans).string();
  const auto lines = detail::readTextLines(scans_csv);
  for (std::size_t r = 0; r < lines.size(); ++r) {
    if (detail::isHeaderRow(lines[r], native::kScansHeader, r == 0))
      continue;
    const std::string where = at(scans_csv, lines[r].number);
    const auto f = detail::splitExactly(lines[r].text, ',', 3, where);
    const long long index = parseInt(f[0], where, "index");
    if (index != static_cast<long long>(ds->scan_stamps_.size()))
      throw std::runtime_error(where + ": index " + f[0] + ", expected "
                               + std::to_string(ds->scan_stamps_.size()));
    ds->scan_stamps_.push_back(parseDouble(f[1], where, "stamp"));
    if (f[2].empty())
      throw std::runtime_error(where + ": empty file name");
    const fs::path file = dir / f[2];
    if (!fs::is_regular_file(file))
      throw std::runtime_error(where + ": scan file " + file.string() + " is missing");
    ds->scan_files_.push_back(file.string());
  }
  checkMonotonic(ds->scan_stamps_, scans_csv);

  const std::string gnss_csv = (dir / native::kGnss).string();
  const std::string imu_csv = (dir / native::kImu).string();
  ds->gnss_ = detail::readGnssCsv(gnss_csv);
  ds->imu_ = detail::readImuCsv(imu_csv);
  ds->checkStreamStamps(gnss_csv, imu_csv);

  // The geodetic position is not stored: it follows from the ENU one and the origin.
  if (ds->info_.enu_origin_lat_lon_alt) {
    const EnuConverter enu(*ds->info_.enu_origin_lat_lon_alt);
    for (auto& f : ds->gnss_)
      if (f.status != GnssStatus::NoFix)
        f.lat_lon_alt = enu.toGeodetic(f.position_enu);
  }

  const fs::path gt = dir / native::kGroundTruth;
  if (fs::exists(gt))
    ds->ground_truth_ = readTum(gt.string());

  const YAML::Node counts = m["counts"];
  try {
    checkCount(counts, "scans", ds->scan_stamps_.size(), manifest, scans_csv);
    checkCount(counts, "gnss", ds->gnss_.size(), manifest, gnss_csv);
    checkCount(counts, "imu", ds->imu_.size(), manifest, imu_csv);
    checkCount(counts, "ground_truth", ds->ground_truth_.size(), manifest, gt.string());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(manifest + ": bad 'counts': " + e.what());
  }

  // An empty scans.csv leaves the time span at zero, whatever the streams hold.
  ds->fillInfo("pcl_penalty_icp dataset", dir_str, SpanWithoutScans::Zero);
  return ds;
}

} // namespace io
} // namespace pcl_penalty_icp
