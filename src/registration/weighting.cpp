#include <pcl_penalty_icp/weighting.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pcl_penalty_icp {

namespace {
std::string
number(double v)
{
  std::ostringstream s;
  s << v;
  return s.str();
}
} // namespace

Weighting
parseWeighting(const std::string& name)
{
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  if (n == "information")
    return Weighting::Information;
  if (n == "paper")
    return Weighting::Paper;
  throw std::invalid_argument("unknown weighting '" + name + "' (information, paper)");
}

std::string
toString(Weighting weighting)
{
  return weighting == Weighting::Information ? "information" : "paper";
}

void
InformationWeighting::validate() const
{
  if (!std::isfinite(range_sigma) || !(range_sigma > 0.0) || range_sigma > 10.0)
    throw std::invalid_argument(
        "pcl_penalty_icp::InformationWeighting: range_sigma must be finite, > 0 and "
        "<= 10 m, got "
        + number(range_sigma));
  if (!std::isfinite(correlation_length) || correlation_length > 1000.0)
    throw std::invalid_argument(
        "pcl_penalty_icp::InformationWeighting: correlation_length must be finite and "
        "<= 1000 m (<= 0: no deflation), got "
        + number(correlation_length));
  if (!std::isfinite(registration_sigma) || registration_sigma < 0.0
      || registration_sigma > 10.0)
    throw std::invalid_argument(
        "pcl_penalty_icp::InformationWeighting: registration_sigma must be finite, >= "
        "0 and <= 10 m (0: no floor), got "
        + number(registration_sigma));
}

} // namespace pcl_penalty_icp
