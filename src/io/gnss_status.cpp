#include <pcl_penalty_icp/io/gnss_status.h>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace io {

GnssStatus
gnssStatusFromNavSat(int status,
                     const Eigen::Matrix3d& covariance,
                     bool covariance_known,
                     double rtk_fixed_max_sigma)
{
  if (status <= kNavSatNoFix)
    return GnssStatus::NoFix;
  if (status != kNavSatGbasFix)
    return GnssStatus::Single;
  if (!covariance_known)
    return GnssStatus::Fixed;
  const double var = std::max(covariance(0, 0), covariance(1, 1));
  return std::sqrt(std::max(var, 0.0)) <= rtk_fixed_max_sigma ? GnssStatus::Fixed
                                                              : GnssStatus::Float;
}

GnssStatus
gnssStatusFromOxtsPosMode(int posmode)
{
  switch (posmode) {
  case 0:  // none
  case 1:  // search
  case 10: // no data
  case 11: // blanked
    return GnssStatus::NoFix;
  case 5:  // RTK float
  case 15: // RTK float, post-processed
  case 9:  // OmniSTAR HP
  case 17: // OmniSTAR XP
    return GnssStatus::Float;
  case 6:  // RTK integer
  case 16: // RTK integer, post-processed
    return GnssStatus::Fixed;
  default:
    return posmode < 0 ? GnssStatus::NoFix : GnssStatus::Single;
  }
}

int
navSatStatusFromGnssStatus(GnssStatus s)
{
  switch (s) {
  case GnssStatus::NoFix:
    return kNavSatNoFix;
  case GnssStatus::Single:
    return kNavSatFix;
  case GnssStatus::Float:
  case GnssStatus::Fixed:
    return kNavSatGbasFix;
  }
  return kNavSatNoFix;
}

} // namespace io
} // namespace pcl_penalty_icp
