// Private to the simulator: numbers as the manifests' sensor notes write them.
#pragma once

#include <iomanip>
#include <sstream>
#include <string>

namespace pcl_penalty_icp {
namespace sim {
namespace detail {

/// 12 significant digits, enough to read the configured value back.
inline std::string
num(double v)
{
  std::ostringstream os;
  os << std::setprecision(12) << v;
  return os.str();
}

} // namespace detail
} // namespace sim
} // namespace pcl_penalty_icp
