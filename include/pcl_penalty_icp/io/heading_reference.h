/**
 * \file heading_reference.h
 * \brief What the yaw of a dataset's IMU orientation is measured against: a
 *        magnetometer (an unknown offset from the map's east, which the mapper
 *        estimates) or true heading (an INS aligned with the map frame).
 */
#pragma once

#include <stdexcept>
#include <string>

namespace pcl_penalty_icp {
namespace io {

/** \brief Reference of the IMU yaw (manifest key `imu_heading`). */
enum class HeadingReference {
  Magnetic, ///< AHRS: R_world_imu = Rz(offset) R_map_imu, offset unknown (default)
  True      ///< INS: R_world_imu = R_map_imu up to the attitude noise
};

/** \brief "magnetic" or "true". */
inline std::string
toString(HeadingReference h)
{
  return h == HeadingReference::True ? "true" : "magnetic";
}

/** \brief Parses "magnetic" or "true"; throws std::invalid_argument naming `where`. */
inline HeadingReference
parseHeadingReference(const std::string& text, const std::string& where)
{
  if (text == "magnetic")
    return HeadingReference::Magnetic;
  if (text == "true")
    return HeadingReference::True;
  throw std::invalid_argument(where + ": IMU heading reference '" + text
                              + "' is not 'magnetic' or 'true'");
}

} // namespace io
} // namespace pcl_penalty_icp
