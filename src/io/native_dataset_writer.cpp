#include <pcl_penalty_icp/io/atomic_file.h>
#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/frame_sync.h>
#include <pcl_penalty_icp/io/native_dataset_writer.h>

#include "text_table.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace pcl_penalty_icp {
namespace io {

using detail::formatDouble;

struct NativeDatasetWriter::Impl
{
  fs::path dir;
  std::vector<double> stamps;
  std::vector<std::string> files;
  bool finished = false;
};

NativeDatasetWriter::NativeDatasetWriter(const std::string& dir)
: impl_(new Impl)
{
  impl_->dir = dir;
  std::error_code ec;
  fs::create_directories(impl_->dir / native::kScanDir, ec);
  if (ec)
    throw std::runtime_error("cannot create dataset folder " + dir + ": "
                             + ec.message());
  // A stale manifest would make this unfinished folder look complete.
  fs::remove(impl_->dir / native::kManifest, ec);
  if (ec)
    throw std::runtime_error("cannot remove the old "
                             + (impl_->dir / native::kManifest).string() + ": "
                             + ec.message());
}

NativeDatasetWriter::~NativeDatasetWriter() = default;

void
NativeDatasetWriter::addScan(double stamp,
                             const pcl::PointCloud<pcl::PointXYZI>& scan,
                             const std::vector<float>& point_time)
{
  if (impl_->finished)
    throw std::logic_error("NativeDatasetWriter::addScan after finish()");
  if (!std::isfinite(stamp)
      || (!impl_->stamps.empty() && !(stamp > impl_->stamps.back())))
    throw std::runtime_error("dataset " + impl_->dir.string() + ": scan stamp "
                             + formatDouble(stamp) + " does not increase");
  char name[32];
  std::snprintf(name, sizeof(name), "%06zu.pcd", impl_->stamps.size());
  const std::string rel = std::string(native::kScanDir) + "/" + name;
  saveScanPcd((impl_->dir / rel).string(), scan, point_time);
  impl_->stamps.push_back(stamp);
  impl_->files.push_back(rel);
}

namespace {

YAML::Node
vectorNode(const double* v, int n)
{
  YAML::Node node(YAML::NodeType::Sequence);
  for (int i = 0; i < n; ++i)
    node.push_back(v[i]);
  node.SetStyle(YAML::EmitterStyle::Flow);
  return node;
}

std::string
gnssCsv(const std::vector<GnssFix>& fixes)
{
  std::ostringstream s;
  s << "# " << native::kGnssHeader << "\n";
  for (const auto& f : fixes) {
    const auto& c = f.covariance;
    s << formatDouble(f.stamp);
    for (int k = 0; k < 3; ++k)
      s << ',' << formatDouble(f.position_enu[k]);
    for (const double v : {c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)})
      s << ',' << formatDouble(v);
    s << ',' << static_cast<int>(f.status) << '\n';
  }
  return s.str();
}

std::string
imuCsv(const std::vector<ImuSample>& samples)
{
  std::ostringstream s;
  s << "# " << native::kImuHeader << "\n";
  for (const auto& m : samples) {
    const auto& q = m.orientation;
    s << formatDouble(m.stamp) << ',' << formatDouble(q.w()) << ','
      << formatDouble(q.x()) << ',' << formatDouble(q.y()) << ','
      << formatDouble(q.z());
    for (int k = 0; k < 3; ++k)
      s << ',' << formatDouble(m.rpy_stddev[k]);
    s << '\n';
  }
  return s.str();
}

} // namespace

void
NativeDatasetWriter::finish(const NativeDatasetContent& content)
{
  if (impl_->finished)
    throw std::logic_error("NativeDatasetWriter::finish called twice");
  const std::string where = "dataset " + impl_->dir.string();
  // Validate everything before writing anything.
  checkMonotonicStamps(content.gnss, where + " GNSS");
  checkMonotonicStamps(content.imu, where + " IMU");
  checkMonotonicStamps(content.ground_truth, where + " ground truth");
  if (!content.ground_truth.empty()
      && content.ground_truth.size() != impl_->stamps.size())
    throw std::runtime_error(where + ": " + std::to_string(content.ground_truth.size())
                             + " ground-truth poses for "
                             + std::to_string(impl_->stamps.size()) + " scans");

  std::ostringstream scans;
  scans << "# " << native::kScansHeader << "\n";
  for (std::size_t i = 0; i < impl_->stamps.size(); ++i)
    scans << i << ',' << formatDouble(impl_->stamps[i]) << ',' << impl_->files[i]
          << '\n';
  writeTextAtomically((impl_->dir / native::kScans).string(), scans.str());
  writeTextAtomically((impl_->dir / native::kGnss).string(), gnssCsv(content.gnss));
  writeTextAtomically((impl_->dir / native::kImu).string(), imuCsv(content.imu));
  const fs::path gt = impl_->dir / native::kGroundTruth;
  if (!content.ground_truth.empty()) {
    writeTum(gt.string(), content.ground_truth);
  } else {
    std::error_code ec;
    fs::remove(gt, ec);
  }

  YAML::Node m;
  m["format"] = native::kFormatName;
  m["version"] = native::kFormatVersion;
  m["name"] = content.name;
  m["preset"] = content.preset;
  m["seed"] = content.seed;
  m["counts"]["scans"] = impl_->stamps.size();
  m["counts"]["gnss"] = content.gnss.size();
  m["counts"]["imu"] = content.imu.size();
  m["counts"]["ground_truth"] = content.ground_truth.size();
  Eigen::Matrix<double, 4, 4, Eigen::RowMajor> T
      = content.extrinsics.T_scan_imu.matrix();
  m["extrinsics"]["T_scan_imu"] = vectorNode(T.data(), 16);
  m["extrinsics"]["gnss_lever_arm_scan"]
      = vectorNode(content.extrinsics.gnss_lever_arm_scan.data(), 3);
  if (content.enu_origin_lat_lon_alt)
    m["enu_origin"] = vectorNode(content.enu_origin_lat_lon_alt->data(), 3);
  if (content.imu_heading)
    m["imu_heading"] = toString(*content.imu_heading);
  if (content.sweep.stamp != SweepTiming::Stamp::None) {
    m["sweep"]["stamp"] = toString(content.sweep.stamp);
    m["sweep"]["clockwise"] = content.sweep.clockwise;
    m["sweep"]["period"] = content.sweep.period;
    m["sweep"]["start_azimuth_deg"] = content.sweep.start_azimuth * 180.0 / M_PI;
  }
  m["sensor"] = YAML::Node(YAML::NodeType::Map);
  for (const auto& [k, v] : content.sensor)
    m["sensor"][k] = v;

  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << m;
  if (!out.good())
    throw std::runtime_error(where
                             + ": cannot encode the manifest: " + out.GetLastError());
  writeTextAtomically((impl_->dir / native::kManifest).string(),
                      std::string("# pcl_penalty_icp dataset manifest\n") + out.c_str()
                          + "\n");
  impl_->finished = true;
}

} // namespace io
} // namespace pcl_penalty_icp
