/**
 * \file enu.h
 * \brief Geodetic (WGS84 lat/lon/alt) to local ENU conversion on
 *        GeographicLib::LocalCartesian, with the fix covariance rotated into the map
 *        frame.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>
#include <pcl_penalty_icp/io/gnss_status.h>

#include <memory>

namespace pcl_penalty_icp {
namespace io {

/** \brief Throws std::runtime_error unless lat in [-90, 90] deg, lon in [-180, 180]
 * deg and all three values (lat, lon, alt) are finite. */
void checkGeodetic(const Eigen::Vector3d& lat_lon_alt);

/** \brief Converts GNSS fixes into the map frame: a local ENU frame (x east, y north,
 * z up, metres) tangent to the WGS84 ellipsoid at an origin.
 *
 * The origin is given, or taken from the first converted fix.
 * \code
 * io::EnuConverter enu;                       // origin at the first fix
 * io::GnssFix fix = enu.toFix(stamp, {lat, lon, alt}, cov_enu_at_fix, status);
 * \endcode
 */
class EnuConverter
{
public:
  /** \brief No origin yet: the first toEnu()/toFix() call sets it. */
  EnuConverter();
  /** \brief Origin given as (lat, lon in deg, alt in m); throws if invalid. */
  explicit EnuConverter(const Eigen::Vector3d& origin_lat_lon_alt);
  ~EnuConverter();
  EnuConverter(const EnuConverter& other);
  EnuConverter& operator=(const EnuConverter& other);

  bool hasOrigin() const;
  /** \brief Sets (or moves) the origin; throws if invalid. */
  void setOrigin(const Eigen::Vector3d& origin_lat_lon_alt);
  /** \brief The origin; throws std::logic_error when none is set. */
  Eigen::Vector3d origin() const;

  /** \brief ENU position of a geodetic point; sets the origin to it if none is set.
   * Throws std::runtime_error on invalid input. */
  Eigen::Vector3d toEnu(const Eigen::Vector3d& lat_lon_alt);

  /** \brief Geodetic position of an ENU point (requires an origin). */
  Eigen::Vector3d toGeodetic(const Eigen::Vector3d& enu) const;

  /** \brief Rotation R_map_local from the ENU frame tangent at `lat_lon_alt` into the
   * map (origin) ENU frame; the identity at the origin, a rotation about up by about
   * dlon*sin(lat) a few km away. */
  Eigen::Matrix3d rotationToMap(const Eigen::Vector3d& lat_lon_alt) const;

  /** \brief A complete fix: position in the map frame and the covariance
   * `covariance_local_enu` (m^2, ENU at the fix, the NavSatFix convention) rotated
   * into the map frame, C_map = R C R^T. Sets the origin if none is set. */
  GnssFix toFix(double stamp,
                const Eigen::Vector3d& lat_lon_alt,
                const Eigen::Matrix3d& covariance_local_enu,
                GnssStatus status);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace io
} // namespace pcl_penalty_icp
