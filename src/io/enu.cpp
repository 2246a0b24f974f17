#include <pcl_penalty_icp/io/enu.h>

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

void
checkGeodetic(const Eigen::Vector3d& lla)
{
  std::ostringstream s;
  s.precision(12);
  if (!lla.allFinite())
    s << "geodetic position (" << lla.x() << ", " << lla.y() << ", " << lla.z()
      << ") is not finite";
  else if (lla.x() < -90.0 || lla.x() > 90.0)
    s << "latitude " << lla.x() << " deg is outside [-90, 90]";
  else if (lla.y() < -180.0 || lla.y() > 180.0)
    s << "longitude " << lla.y() << " deg is outside [-180, 180]";
  else
    return;
  throw std::runtime_error(s.str());
}

struct EnuConverter::Impl
{
  bool has_origin = false;
  GeographicLib::LocalCartesian lc;
};

EnuConverter::EnuConverter()
: impl_(new Impl)
{}

EnuConverter::EnuConverter(const Eigen::Vector3d& origin)
: impl_(new Impl)
{
  setOrigin(origin);
}

EnuConverter::~EnuConverter() = default;

EnuConverter::EnuConverter(const EnuConverter& other)
: impl_(new Impl(*other.impl_))
{}

EnuConverter&
EnuConverter::operator=(const EnuConverter& other)
{
  *impl_ = *other.impl_;
  return *this;
}

bool
EnuConverter::hasOrigin() const
{
  return impl_->has_origin;
}

void
EnuConverter::setOrigin(const Eigen::Vector3d& origin)
{
  checkGeodetic(origin);
  impl_->lc.Reset(origin.x(), origin.y(), origin.z());
  impl_->has_origin = true;
}

Eigen::Vector3d
EnuConverter::origin() const
{
  if (!impl_->has_origin)
    throw std::logic_error("EnuConverter::origin: no origin set yet");
  return {impl_->lc.LatitudeOrigin(),
          impl_->lc.LongitudeOrigin(),
          impl_->lc.HeightOrigin()};
}

Eigen::Vector3d
EnuConverter::toEnu(const Eigen::Vector3d& lla)
{
  checkGeodetic(lla);
  if (!impl_->has_origin)
    setOrigin(lla);
  Eigen::Vector3d enu;
  impl_->lc.Forward(lla.x(), lla.y(), lla.z(), enu.x(), enu.y(), enu.z());
  return enu;
}

Eigen::Vector3d
EnuConverter::toGeodetic(const Eigen::Vector3d& enu) const
{
  if (!impl_->has_origin)
    throw std::logic_error("EnuConverter::toGeodetic: no origin set yet");
  if (!enu.allFinite())
    throw std::runtime_error("EnuConverter::toGeodetic: ENU position is not finite");
  Eigen::Vector3d lla;
  impl_->lc.Reverse(enu.x(), enu.y(), enu.z(), lla.x(), lla.y(), lla.z());
  return lla;
}

Eigen::Matrix3d
EnuConverter::rotationToMap(const Eigen::Vector3d& lla) const
{
  if (!impl_->has_origin)
    throw std::logic_error("EnuConverter::rotationToMap: no origin set yet");
  checkGeodetic(lla);
  // LocalCartesian's M (row-major) maps vectors in the ENU frame at the point into
  // the origin's ENU frame.
  std::vector<double> M(9);
  double x, y, z;
  impl_->lc.Forward(lla.x(), lla.y(), lla.z(), x, y, z, M);
  Eigen::Matrix3d R;
  for (int k = 0; k < 9; ++k)
    R(k / 3, k % 3) = M[k];
  return R;
}

GnssFix
EnuConverter::toFix(double stamp,
                    const Eigen::Vector3d& lla,
                    const Eigen::Matrix3d& covariance_local_enu,
                    GnssStatus status)
{
  if (!covariance_local_enu.allFinite())
    throw std::runtime_error("GNSS covariance is not finite");
  GnssFix fix;
  fix.stamp = stamp;
  fix.position_enu = toEnu(lla);
  const Eigen::Matrix3d R = rotationToMap(lla);
  fix.covariance = R * covariance_local_enu * R.transpose();
  fix.covariance = 0.5 * (fix.covariance + fix.covariance.transpose()).eval();
  fix.status = status;
  fix.lat_lon_alt = lla;
  return fix;
}

} // namespace io
} // namespace pcl_penalty_icp
