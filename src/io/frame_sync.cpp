#include <pcl_penalty_icp/io/frame_sync.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {

void
checkMonotonic(const std::vector<double>& stamps, const std::string& what)
{
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    if (!std::isfinite(stamps[i]))
      throw std::runtime_error(what + ": stamp " + std::to_string(i)
                               + " is not finite");
    if (i > 0 && !(stamps[i] > stamps[i - 1])) {
      std::ostringstream s;
      s.precision(17);
      s << what << ": stamps out of order at record " << i << " (" << stamps[i]
        << " after " << stamps[i - 1] << ")";
      throw std::runtime_error(s.str());
    }
  }
}

std::optional<GnssFix>
nearestFix(const std::vector<GnssFix>& fixes, double stamp, double max_dt)
{
  auto it = std::lower_bound(fixes.begin(),
                             fixes.end(),
                             stamp,
                             [](const GnssFix& f, double t) { return f.stamp < t; });
  const GnssFix* best = nullptr;
  double best_dt = max_dt;
  auto consider = [&](auto candidate) {
    for (; candidate >= fixes.begin() && candidate < fixes.end();) {
      if (candidate->status != GnssStatus::NoFix) {
        const double dt = std::abs(candidate->stamp - stamp);
        if (dt <= best_dt) {
          best_dt = dt;
          best = &*candidate;
        }
      }
      break;
    }
  };
  consider(it);
  if (it != fixes.begin())
    consider(it - 1);
  if (!best)
    return std::nullopt;
  return *best;
}

std::optional<GnssFix>
interpolateFix(const std::vector<GnssFix>& fixes,
               double stamp,
               double max_gap,
               double max_extrapolation)
{
  auto hi = std::lower_bound(fixes.begin(),
                             fixes.end(),
                             stamp,
                             [](const GnssFix& f, double t) { return f.stamp < t; });
  // Nearest valid fix on each side.
  auto after = hi;
  while (after != fixes.end() && after->status == GnssStatus::NoFix)
    ++after;
  auto before = hi;
  bool have_before = false;
  while (before != fixes.begin()) {
    --before;
    if (before->status != GnssStatus::NoFix) {
      have_before = true;
      break;
    }
  }
  if (after != fixes.end() && after->stamp == stamp)
    return *after;
  if (have_before && after != fixes.end() && stamp - before->stamp <= max_gap
      && after->stamp - stamp <= max_gap) {
    const double u = (stamp - before->stamp) / (after->stamp - before->stamp);
    GnssFix out = *before;
    out.stamp = stamp;
    out.position_enu = (1.0 - u) * before->position_enu + u * after->position_enu;
    out.covariance = (1.0 - u) * before->covariance + u * after->covariance;
    out.status = static_cast<int>(before->status) < static_cast<int>(after->status)
                     ? before->status
                     : after->status;
    if (before->lat_lon_alt && after->lat_lon_alt)
      out.lat_lon_alt = (1.0 - u) * *before->lat_lon_alt + u * *after->lat_lon_alt;
    return out;
  }
  const GnssFix* best = nullptr;
  double best_dt = max_extrapolation;
  if (have_before && stamp - before->stamp <= best_dt) {
    best = &*before;
    best_dt = stamp - before->stamp;
  }
  if (after != fixes.end() && after->stamp - stamp <= best_dt)
    best = &*after;
  if (!best)
    return std::nullopt;
  return *best;
}

std::optional<ImuSample>
interpolateImu(const std::vector<ImuSample>& samples, double stamp, double max_gap)
{
  if (samples.empty())
    return std::nullopt;
  auto hi = std::lower_bound(samples.begin(),
                             samples.end(),
                             stamp,
                             [](const ImuSample& s, double t) { return s.stamp < t; });
  if (hi != samples.end() && hi->stamp == stamp)
    return *hi;
  if (hi == samples.begin() || hi == samples.end()) {
    // Outside the stream: accept the end sample only when it is close enough.
    const ImuSample& end = (hi == samples.begin()) ? samples.front() : samples.back();
    if (std::abs(end.stamp - stamp) <= 0.5 * max_gap)
      return end;
    return std::nullopt;
  }
  const ImuSample& a = *(hi - 1);
  const ImuSample& b = *hi;
  if (stamp - a.stamp > max_gap || b.stamp - stamp > max_gap)
    return std::nullopt;
  const double u = (stamp - a.stamp) / (b.stamp - a.stamp);
  ImuSample out;
  out.stamp = stamp;
  out.orientation = a.orientation.slerp(u, b.orientation).normalized();
  out.rpy_stddev = (1.0 - u) * a.rpy_stddev + u * b.rpy_stddev;
  return out;
}

} // namespace io
} // namespace pcl_penalty_icp
