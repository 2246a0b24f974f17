/**
 * \file gnss_status.h
 * \brief Mapping of receiver status codes (ROS NavSatStatus, OXTS position mode) onto
 *        io::GnssStatus, which is how the mapper weighs a fix.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>

namespace pcl_penalty_icp {
namespace io {

/** \brief sensor_msgs/NavSatStatus codes. */
enum NavSatStatusCode : int {
  kNavSatNoFix = -1,  ///< STATUS_NO_FIX
  kNavSatFix = 0,     ///< STATUS_FIX (unaugmented)
  kNavSatSbasFix = 1, ///< STATUS_SBAS_FIX (satellite-based augmentation)
  kNavSatGbasFix = 2  ///< STATUS_GBAS_FIX (ground-based augmentation: DGPS / RTK)
};

/** \brief Maps a NavSatFix status to GnssStatus.
 *
 * NO_FIX -> NoFix; FIX and SBAS_FIX -> Single (metre level). NavSatFix has no RTK
 * fixed/float distinction (drivers report both as GBAS_FIX), so GBAS_FIX is split
 * with the reported covariance: Fixed when the horizontal standard deviation
 * sqrt(max(c_ee, c_nn)) is at most `rtk_fixed_max_sigma` (or when the covariance is
 * unknown), Float otherwise. Unknown codes below -1 are NoFix, above 2 Single.
 * \param[in] status NavSatStatus.status
 * \param[in] covariance position covariance (m^2, ENU)
 * \param[in] covariance_known false for COVARIANCE_TYPE_UNKNOWN
 * \param[in] rtk_fixed_max_sigma threshold in m (default 0.1) */
GnssStatus gnssStatusFromNavSat(int status,
                                const Eigen::Matrix3d& covariance,
                                bool covariance_known,
                                double rtk_fixed_max_sigma = 0.1);

/** \brief Maps an OXTS position mode (KITTI oxts `posmode`) to GnssStatus:
 * 0 none, 1 search, 10 no data, 11 blanked -> NoFix; 5 / 15 RTK float, 9 OmniSTAR HP,
 * 17 OmniSTAR XP -> Float; 6 / 16 RTK integer -> Fixed; the others (Doppler, SPS,
 * differential, WAAS, OmniSTAR VBS, CDGPS and unknown codes) -> Single. */
GnssStatus gnssStatusFromOxtsPosMode(int posmode);

/** \brief The NavSatStatus code that best represents `s` (Fixed and Float ->
 * GBAS_FIX, Single -> FIX, NoFix -> NO_FIX), for writers. */
int navSatStatusFromGnssStatus(GnssStatus s);

} // namespace io
} // namespace pcl_penalty_icp
