#include <pcl_penalty_icp/io/kitti_raw_format.h>
#include <pcl_penalty_icp/sim/real_sequence.h>
#include <pcl_penalty_icp/sim/trajectory_streams.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace pcl_penalty_icp {
namespace sim {

namespace {

bool
isNumber(const std::string& s)
{
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isdigit(c);
  });
}

/// Files of `dir` with extension `ext` (or .bin/.pcd when empty, one kind only),
/// numeric stems in numeric order, otherwise by name.
std::vector<fs::path>
listFiles(const fs::path& dir, const std::vector<std::string>& exts)
{
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file()
        && std::find(exts.begin(), exts.end(), it->path().extension().string())
               != exts.end())
      files.push_back(it->path());
  if (ec)
    throw std::runtime_error(dir.string() + ": cannot list folder (" + ec.message()
                             + ")");
  const bool numeric = std::all_of(files.begin(), files.end(), [](const fs::path& p) {
    return isNumber(p.stem().string());
  });
  std::sort(
      files.begin(), files.end(), [numeric](const fs::path& a, const fs::path& b) {
        if (numeric && a.stem().string().size() != b.stem().string().size())
          return a.stem().string().size() < b.stem().string().size();
        return a.filename().string() < b.filename().string();
      });
  return files;
}

/// T_body_scan from a KITTI R:/T: file or a file of 12 numbers.
Eigen::Isometry3d
readCalibration(const std::string& path, bool invert)
{
  if (!fs::is_regular_file(path))
    throw std::runtime_error(path + ": calibration file not found");
  Eigen::Isometry3d T;
  try {
    T = io::readKittiRigidCalib(path);
  } catch (const std::runtime_error&) {
    const auto poses = io::readKittiPoses(path);
    if (poses.size() != 1)
      throw std::runtime_error(path
                               + ": a calibration is one R:/T: pair or one row "
                                 "of 12 numbers, found "
                               + std::to_string(poses.size()) + " rows");
    T = poses.front();
  }
  return invert ? T.inverse() : T;
}

} // namespace

RealSequence
openRealSequence(const RealSequenceOptions& o)
{
  RealSequence seq;
  const fs::path root(o.scans);
  if (!fs::is_directory(root))
    throw std::runtime_error(o.scans + ": not a folder");
  const bool keyframes
      = fs::is_directory(root / "clouds") && fs::is_directory(root / "poses");
  seq.keyframes_layout = keyframes;
  const fs::path scan_dir = keyframes ? root / "clouds" : root;
  for (const auto& p : listFiles(scan_dir, {".bin"}))
    seq.scan_files.push_back(p.string());
  if (!seq.scan_files.empty())
    seq.sweep = io::SweepTiming::kitti();
  const auto pcds = listFiles(scan_dir, {".pcd"});
  if (!seq.scan_files.empty() && !pcds.empty())
    throw std::runtime_error(scan_dir.string()
                             + ": holds both .bin and .pcd scans; keep one kind");
  for (const auto& p : pcds)
    seq.scan_files.push_back(p.string());
  if (seq.scan_files.empty())
    throw std::runtime_error(scan_dir.string() + ": no scans (.bin or .pcd files)");

  // Stamps.
  for (const fs::path& ts :
       {scan_dir / "timestamps.txt", scan_dir.parent_path() / "timestamps.txt"}) {
    if (keyframes || !fs::is_regular_file(ts))
      continue;
    seq.stamps = io::readTimestamps(ts.string());
    if (seq.stamps.size() != seq.scan_files.size())
      throw std::runtime_error(
          ts.string() + ": " + std::to_string(seq.stamps.size()) + " timestamps for "
          + std::to_string(seq.scan_files.size()) + " scans in " + scan_dir.string());
    seq.stamp_source = ts.string();
    break;
  }
  if (seq.stamps.empty()) {
    if (!(o.period > 0.0) || !std::isfinite(o.period))
      throw std::runtime_error(scan_dir.string()
                               + ": the scans have no timestamps.txt; state the "
                                 "scan period (--period)");
    for (std::size_t i = 0; i < seq.scan_files.size(); ++i)
      seq.stamps.push_back(static_cast<double>(i) * o.period);
    seq.stamp_source = "period " + std::to_string(o.period) + " s";
  }

  // Ground truth.
  const std::string traj
      = !o.trajectory.empty() ? o.trajectory
                              : (keyframes ? (root / "poses").string() : std::string());
  if (traj.empty())
    throw std::runtime_error(o.scans + ": no ground-truth trajectory given");
  if (!fs::exists(traj))
    throw std::runtime_error(traj + ": trajectory not found");
  const Eigen::Isometry3d T_body_scan
      = o.calibration.empty() ? Eigen::Isometry3d::Identity()
                              : readCalibration(o.calibration, o.invert_calibration);
  std::vector<Eigen::Isometry3d> poses; // one per scan (pose lists)
  if (fs::is_directory(traj)) {
    seq.trajectory_kind = "poses folder";
    for (const auto& p : listFiles(traj, {".txt"})) {
      const auto one = io::readKittiPoses(p.string());
      if (one.size() != 1)
        throw std::runtime_error(p.string() + ": expected one 3x4 pose, found "
                                 + std::to_string(one.size()));
      poses.push_back(one.front());
    }
  } else {
    // A TUM row has 8 numbers, a KITTI one 12: readTum refuses the other kind.
    try {
      const auto tum = io::readTum(traj);
      seq.trajectory_kind = "TUM";
      const double t0 = seq.stamps.front(), t1 = seq.stamps.back();
      if (tum.empty() || tum.front().stamp > t0 + 1e-9 || tum.back().stamp < t1 - 1e-9)
        throw std::runtime_error(
            traj + ": the trajectory ("
            + (tum.empty() ? std::string("no poses")
                           : std::to_string(tum.front().stamp) + " .. "
                                 + std::to_string(tum.back().stamp) + " s")
            + ") does not cover the scans' stamps (" + std::to_string(t0) + " .. "
            + std::to_string(t1) + " s, " + seq.stamp_source + ")");
      Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
      shift.translation() = -(interpolatePose(tum, t0) * T_body_scan).translation();
      for (const auto& p : tum)
        seq.trajectory.push_back({p.stamp, shift * p.pose * T_body_scan});
    } catch (const std::runtime_error& tum_error) {
      if (seq.trajectory_kind == "TUM")
        throw;
      try {
        poses = io::readKittiPoses(traj);
      } catch (const std::runtime_error& kitti_error) {
        throw std::runtime_error(traj + ": neither a TUM trajectory ("
                                 + tum_error.what() + ") nor KITTI poses ("
                                 + kitti_error.what() + ")");
      }
      seq.trajectory_kind = "KITTI poses";
    }
  }
  if (seq.trajectory_kind != "TUM") {
    if (poses.size() != seq.scan_files.size())
      throw std::runtime_error(traj + ": " + std::to_string(poses.size())
                               + " poses for " + std::to_string(seq.scan_files.size())
                               + " scans in " + scan_dir.string());
    const Eigen::Isometry3d first_inv = (poses.front() * T_body_scan).inverse();
    for (std::size_t i = 0; i < poses.size(); ++i)
      seq.trajectory.push_back({seq.stamps[i], first_inv * poses[i] * T_body_scan});
  }
  for (const double t : seq.stamps)
    seq.ground_truth.push_back({t, interpolatePose(seq.trajectory, t)});
  return seq;
}

} // namespace sim
} // namespace pcl_penalty_icp
