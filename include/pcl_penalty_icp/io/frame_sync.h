/**
 * \file frame_sync.h
 * \brief Time synchronisation of GNSS and IMU streams to scan stamps.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>

#include <optional>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief Checks that stamps are finite and strictly increasing; throws
 * std::runtime_error naming `what` and the first offending index otherwise. */
void checkMonotonic(const std::vector<double>& stamps, const std::string& what);

/** \brief checkMonotonic on the `stamp` members of `records` (GNSS fixes, IMU
 * samples, stamped poses). */
template <typename Record>
void
checkMonotonicStamps(const std::vector<Record>& records, const std::string& what)
{
  std::vector<double> stamps;
  stamps.reserve(records.size());
  for (const auto& r : records)
    stamps.push_back(r.stamp);
  checkMonotonic(stamps, what);
}

/** \brief The fix nearest to `stamp` if it lies within `max_dt` seconds (a dropout
 * otherwise). `fixes` must be sorted by stamp. Fixes with status NoFix are skipped. */
std::optional<GnssFix>
nearestFix(const std::vector<GnssFix>& fixes, double stamp, double max_dt = 0.11);

/** \brief The antenna position at `stamp`, linearly interpolated between the two
 * bracketing valid fixes when both lie within `max_gap` seconds of it (covariance
 * blended the same way, status the worse of the two); otherwise the nearest valid fix
 * if it lies within `max_extrapolation` seconds; otherwise none (a dropout). A moving
 * platform (5 m/s) travels 0.5 m between 10 Hz fixes, far more than an RTK sigma, so
 * the nearest fix alone would be a biased penalty. `fixes` must be sorted by stamp. */
std::optional<GnssFix> interpolateFix(const std::vector<GnssFix>& fixes,
                                      double stamp,
                                      double max_gap = 0.25,
                                      double max_extrapolation = 0.02);

/** \brief The orientation at `stamp`, slerped between the two bracketing samples when
 * both lie within `max_gap` seconds of it; none otherwise. `samples` sorted by stamp.
 */
std::optional<ImuSample> interpolateImu(const std::vector<ImuSample>& samples,
                                        double stamp,
                                        double max_gap = 0.25);

} // namespace io
} // namespace pcl_penalty_icp
