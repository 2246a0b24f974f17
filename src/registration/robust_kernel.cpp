#include <pcl_penalty_icp/robust_kernel.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace pcl_penalty_icp {

double
RobustKernel::weight(double r) const
{
  r = std::abs(r);
  const double k = scale;
  const double u2 = (r / k) * (r / k);
  switch (type) {
  case RobustKernelType::None:
    return 1.0;
  case RobustKernelType::Huber:
    return r <= k ? 1.0 : k / r;
  case RobustKernelType::Cauchy:
    return 1.0 / (1.0 + u2);
  case RobustKernelType::GemanMcClure:
    return 1.0 / ((1.0 + u2) * (1.0 + u2));
  case RobustKernelType::Welsch:
    return std::exp(-u2);
  }
  return 1.0;
}

double
RobustKernel::rho(double r) const
{
  r = std::abs(r);
  const double k = scale;
  const double u2 = (r / k) * (r / k);
  switch (type) {
  case RobustKernelType::None:
    return 0.5 * r * r;
  case RobustKernelType::Huber:
    return r <= k ? 0.5 * r * r : k * (r - 0.5 * k);
  case RobustKernelType::Cauchy:
    return 0.5 * k * k * std::log1p(u2);
  case RobustKernelType::GemanMcClure:
    return 0.5 * r * r / (1.0 + u2);
  case RobustKernelType::Welsch:
    return 0.5 * k * k * (1.0 - std::exp(-u2));
  }
  return 0.5 * r * r;
}

double
robustSpread(std::vector<double>& r, int dof)
{
  if (r.empty())
    return 0.0;
  const auto mid = r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2);
  std::nth_element(r.begin(), mid, r.end());
  // Medians of |N(0, 1)| (0.6745) and of chi with 3 degrees of freedom (1.538).
  return *mid / (dof == 3 ? 1.5382 : 0.67449);
}

RobustKernelType
parseRobustKernelType(const std::string& name)
{
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  if (n == "none" || n == "l2")
    return RobustKernelType::None;
  if (n == "huber")
    return RobustKernelType::Huber;
  if (n == "cauchy")
    return RobustKernelType::Cauchy;
  if (n == "geman-mcclure" || n == "gemanmcclure" || n == "gm")
    return RobustKernelType::GemanMcClure;
  if (n == "welsch")
    return RobustKernelType::Welsch;
  throw std::invalid_argument("unknown robust kernel '" + name
                              + "' (none, huber, cauchy, geman-mcclure, welsch)");
}

std::string
toString(RobustKernelType type)
{
  switch (type) {
  case RobustKernelType::None:
    return "none";
  case RobustKernelType::Huber:
    return "huber";
  case RobustKernelType::Cauchy:
    return "cauchy";
  case RobustKernelType::GemanMcClure:
    return "geman-mcclure";
  case RobustKernelType::Welsch:
    return "welsch";
  }
  return "none";
}

} // namespace pcl_penalty_icp
