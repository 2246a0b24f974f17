/**
 * \file native_csv.h
 * \brief Private: the GNSS and IMU CSV streams of the native dataset format.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>

#include "text_table.h"

#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

/** \brief True for an uncommented header row (accepted as the first row of a CSV). */
bool isHeaderRow(const TextLine& line, const char* header, bool first);

/** \brief Reads gnss.csv; throws naming file:line for a wrong field count, a bad
 * number, a negative variance or an unknown status. */
std::vector<GnssFix> readGnssCsv(const std::string& path);

/** \brief Reads imu.csv; throws naming file:line for a wrong field count, a bad
 * number, a non-unit quaternion or a negative standard deviation. */
std::vector<ImuSample> readImuCsv(const std::string& path);

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
