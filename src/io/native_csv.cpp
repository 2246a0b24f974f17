#include <pcl_penalty_icp/io/native_format.h>

#include "native_csv.h"

#include <cmath>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

bool
isHeaderRow(const detail::TextLine& line, const char* header, bool first)
{
  return first && line.text == header;
}

std::vector<GnssFix>
readGnssCsv(const std::string& path)
{
  std::vector<GnssFix> fixes;
  static const char* names[]
      = {"stamp", "e", "n", "u", "c_ee", "c_en", "c_eu", "c_nn", "c_nu", "c_uu"};
  const auto lines = detail::readTextLines(path);
  for (std::size_t r = 0; r < lines.size(); ++r) {
    if (isHeaderRow(lines[r], native::kGnssHeader, r == 0))
      continue;
    const std::string where = at(path, lines[r].number);
    const auto f = detail::splitExactly(lines[r].text, ',', 11, where);
    double v[10];
    for (int k = 0; k < 10; ++k)
      v[k] = parseDouble(f[k], where, names[k]);
    GnssFix fix;
    fix.stamp = v[0];
    fix.position_enu << v[1], v[2], v[3];
    fix.covariance << v[4], v[5], v[6], v[5], v[7], v[8], v[6], v[8], v[9];
    if (v[4] < 0 || v[7] < 0 || v[9] < 0)
      throw std::runtime_error(where + ": negative variance in the covariance");
    const long long status = parseInt(f[10], where, "status");
    if (status < -1 || status > 2)
      throw std::runtime_error(where + ": status " + std::to_string(status)
                               + " is not one of -1 (no fix), 0, 1, 2 (RTK fixed)");
    fix.status = static_cast<GnssStatus>(status);
    fixes.push_back(fix);
  }
  return fixes;
}

std::vector<ImuSample>
readImuCsv(const std::string& path)
{
  std::vector<ImuSample> samples;
  static const char* names[]
      = {"stamp", "qw", "qx", "qy", "qz", "sd_roll", "sd_pitch", "sd_yaw"};
  const auto lines = detail::readTextLines(path);
  for (std::size_t r = 0; r < lines.size(); ++r) {
    if (isHeaderRow(lines[r], native::kImuHeader, r == 0))
      continue;
    const std::string where = at(path, lines[r].number);
    const auto f = detail::splitExactly(lines[r].text, ',', 8, where);
    double v[8];
    for (int k = 0; k < 8; ++k)
      v[k] = parseDouble(f[k], where, names[k]);
    ImuSample s;
    s.stamp = v[0];
    Eigen::Quaterniond q(v[1], v[2], v[3], v[4]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw std::runtime_error(where + ": quaternion is not unit (norm "
                               + std::to_string(q.norm()) + ")");
    s.orientation = std::abs(q.norm() - 1.0) < 1e-15 ? q : q.normalized();
    s.rpy_stddev << v[5], v[6], v[7];
    if ((s.rpy_stddev.array() < 0).any())
      throw std::runtime_error(where + ": negative standard deviation");
    samples.push_back(s);
  }
  return samples;
}

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
