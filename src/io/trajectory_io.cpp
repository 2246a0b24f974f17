#include <pcl_penalty_icp/io/atomic_file.h>
#include <pcl_penalty_icp/io/frame_sync.h>
#include <pcl_penalty_icp/io/trajectory_io.h>

#include "text_table.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {

using detail::at;
using detail::formatDouble;
using detail::parseDouble;

std::vector<StampedPose>
readTum(const std::string& path)
{
  std::vector<StampedPose> poses;
  std::vector<double> stamps;
  static const char* names[] = {"stamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  for (const auto& line : detail::readTextLines(path)) {
    const std::string where = at(path, line.number);
    const auto f = detail::splitExactly(line.text, ' ', 8, where);
    double v[8];
    for (int k = 0; k < 8; ++k)
      v[k] = parseDouble(f[k], where, names[k]);
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-2)
      throw std::runtime_error(where + ": quaternion is not unit (norm "
                               + std::to_string(q.norm()) + ")");
    StampedPose p;
    p.stamp = v[0];
    p.pose.linear() = q.normalized().toRotationMatrix();
    p.pose.translation() << v[1], v[2], v[3];
    poses.push_back(p);
    stamps.push_back(p.stamp);
  }
  checkMonotonic(stamps, path);
  return poses;
}

void
writeTum(const std::string& path, const std::vector<StampedPose>& poses)
{
  std::ostringstream s;
  s << "# timestamp tx ty tz qx qy qz qw\n";
  for (const auto& p : poses) {
    Eigen::Quaterniond q(p.pose.rotation());
    if (q.w() < 0)
      q.coeffs() = -q.coeffs();
    const Eigen::Vector3d t = p.pose.translation();
    s << formatDouble(p.stamp) << ' ' << formatDouble(t.x()) << ' '
      << formatDouble(t.y()) << ' ' << formatDouble(t.z()) << ' ' << formatDouble(q.x())
      << ' ' << formatDouble(q.y()) << ' ' << formatDouble(q.z()) << ' '
      << formatDouble(q.w()) << '\n';
  }
  writeTextAtomically(path, s.str());
}

std::vector<Eigen::Isometry3d>
readKittiPoses(const std::string& path)
{
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& line : detail::readTextLines(path)) {
    const std::string where = at(path, line.number);
    const auto f = detail::splitExactly(line.text, ' ', 12, where);
    Eigen::Matrix<double, 3, 4> m;
    for (int k = 0; k < 12; ++k)
      m(k / 4, k % 4) = parseDouble(f[k], where, "element " + std::to_string(k));
    const Eigen::Matrix3d r = m.leftCols<3>();
    const double err = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
    if (err > 1e-3 || r.determinant() < 0)
      throw std::runtime_error(where + ": the 3x3 block is not a rotation");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(r).normalized().toRotationMatrix();
    T.translation() = m.col(3);
    poses.push_back(T);
  }
  return poses;
}

void
writeKittiPoses(const std::string& path, const std::vector<Eigen::Isometry3d>& poses)
{
  std::ostringstream s;
  for (const auto& T : poses) {
    const Eigen::Matrix4d m = T.matrix();
    for (int k = 0; k < 12; ++k)
      s << (k ? " " : "") << formatDouble(m(k / 4, k % 4));
    s << '\n';
  }
  writeTextAtomically(path, s.str());
}

void
writeKittiPoses(const std::string& path, const std::vector<StampedPose>& poses)
{
  std::vector<Eigen::Isometry3d> T;
  T.reserve(poses.size());
  for (const auto& p : poses)
    T.push_back(p.pose);
  writeKittiPoses(path, T);
}

} // namespace io
} // namespace pcl_penalty_icp
