#include "ros_conversions.h"
#include "text_table.h"

#include <pcl_penalty_icp/io/cloud_io.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

namespace {

using sensor_msgs::PointField;

/// Reads one numeric field value as double.
double
readValue(const std::uint8_t* p, std::uint8_t type)
{
  switch (type) {
  case PointField::INT8: {
    std::int8_t v;
    std::memcpy(&v, p, 1);
    return v;
  }
  case PointField::UINT8:
    return *p;
  case PointField::INT16: {
    std::int16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  case PointField::UINT16: {
    std::uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  case PointField::INT32: {
    std::int32_t v;
    std::memcpy(&v, p, 4);
    return v;
  }
  case PointField::UINT32: {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
  }
  case PointField::FLOAT32: {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  default: {
    double v;
    std::memcpy(&v, p, 8);
    return v;
  }
  }
}

std::size_t
sizeOf(std::uint8_t type)
{
  switch (type) {
  case PointField::INT8:
  case PointField::UINT8:
    return 1;
  case PointField::INT16:
  case PointField::UINT16:
    return 2;
  case PointField::INT32:
  case PointField::UINT32:
  case PointField::FLOAT32:
    return 4;
  case PointField::FLOAT64:
    return 8;
  default:
    return 0;
  }
}

} // namespace

double
stampOf(const std_msgs::Header& h, double fallback)
{
  return h.stamp.isZero() ? fallback : h.stamp.toSec();
}

void
pointCloud2ToScan(const sensor_msgs::PointCloud2& msg,
                  const std::string& where,
                  pcl::PointCloud<pcl::PointXYZI>& scan,
                  std::vector<float>& point_time)
{
  if (msg.is_bigendian)
    throw std::runtime_error(where + ": big-endian PointCloud2 is not supported");
  const PointField* fx = nullptr;
  const PointField* fy = nullptr;
  const PointField* fz = nullptr;
  const PointField* fi = nullptr;
  const PointField* ft = nullptr;
  double t_scale = 1.0;
  // All size arithmetic in 64 bits: the message's fields are 32-bit and their
  // products wrap (width = point_step = 65536 gives 0).
  for (const auto& f : msg.fields) {
    const std::uint64_t size = sizeOf(f.datatype);
    if (size == 0 || std::uint64_t{f.offset} + size > msg.point_step)
      throw std::runtime_error(where + ": field '" + f.name
                               + "' has an unknown type or lies outside point_step");
    if (f.name == "x")
      fx = &f;
    else if (f.name == "y")
      fy = &f;
    else if (f.name == "z")
      fz = &f;
    else if (f.name == "intensity")
      fi = &f;
    else if ((f.name == "t" || f.name == "time" || f.name == "offset_time") && !ft) {
      ft = &f;
      const bool integral
          = f.datatype != PointField::FLOAT32 && f.datatype != PointField::FLOAT64;
      t_scale = integral ? 1e-9 : 1.0; // integer times are nanoseconds
    }
  }
  if (!fx || !fy || !fz)
    throw std::runtime_error(where + ": PointCloud2 has no x, y and z fields");
  const std::uint64_t n = std::uint64_t{msg.width} * msg.height;
  const std::uint64_t row_bytes = std::uint64_t{msg.width} * msg.point_step;
  if (n > 0 && msg.point_step == 0)
    throw std::runtime_error(where + ": PointCloud2 has point_step 0 for "
                             + std::to_string(n) + " points");
  if (n > 0 && std::uint64_t{msg.row_step} < row_bytes)
    throw std::runtime_error(where + ": PointCloud2 row_step "
                             + std::to_string(msg.row_step) + " is less than width "
                             + std::to_string(msg.width) + " x point_step "
                             + std::to_string(msg.point_step));
  if (n > 0
      && std::uint64_t{msg.data.size()}
             < std::uint64_t{msg.row_step} * (msg.height - 1) + row_bytes)
    throw std::runtime_error(
        where + ": PointCloud2 data size " + std::to_string(msg.data.size())
        + " does not hold " + std::to_string(n) + " points (width "
        + std::to_string(msg.width) + ", height " + std::to_string(msg.height)
        + ", row_step " + std::to_string(msg.row_step) + ")");
  scan.clear();
  point_time.clear();
  if (n == 0)
    return;
  scan.reserve(n);
  if (ft)
    point_time.reserve(n);
  bool dense = true;
  for (std::uint32_t r = 0; r < msg.height; ++r) {
    const std::uint8_t* row
        = msg.data.data() + static_cast<std::size_t>(r) * msg.row_step;
    for (std::uint32_t c = 0; c < msg.width; ++c) {
      const std::uint8_t* p = row + static_cast<std::size_t>(c) * msg.point_step;
      pcl::PointXYZI q;
      q.x = static_cast<float>(readValue(p + fx->offset, fx->datatype));
      q.y = static_cast<float>(readValue(p + fy->offset, fy->datatype));
      q.z = static_cast<float>(readValue(p + fz->offset, fz->datatype));
      q.intensity
          = fi ? static_cast<float>(readValue(p + fi->offset, fi->datatype)) : 0.f;
      for (const float v : {q.x, q.y, q.z}) {
        if (std::isnan(v))
          dense = false;
        else if (!(std::abs(v) <= kMaxScanCoordinate))
          throw std::runtime_error(where + ": point " + std::to_string(scan.size())
                                   + " has a coordinate " + formatDouble(v)
                                   + " beyond the plausible "
                                   + formatDouble(kMaxScanCoordinate) + " m");
      }
      scan.push_back(q);
      if (ft) {
        const double t = readValue(p + ft->offset, ft->datatype) * t_scale;
        if (!std::isfinite(t))
          throw std::runtime_error(where + ": point " + std::to_string(scan.size() - 1)
                                   + " has a non-finite time");
        point_time.push_back(static_cast<float>(t));
      }
    }
  }
  scan.width = msg.width;
  scan.height = msg.height;
  scan.is_dense = dense;
}

GnssFix
navSatFixToFix(const sensor_msgs::NavSatFix& msg,
               double stamp,
               EnuConverter& enu,
               const std::string& where)
{
  GnssFix fix;
  fix.stamp = stamp;
  const Eigen::Vector3d lla(msg.latitude, msg.longitude, msg.altitude);
  if (msg.status.status <= sensor_msgs::NavSatStatus::STATUS_NO_FIX
      || !lla.allFinite()) {
    fix.status = GnssStatus::NoFix;
    return fix;
  }
  const bool known
      = msg.position_covariance_type != sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  Eigen::Matrix3d cov;
  for (int k = 0; k < 9; ++k)
    cov(k / 3, k % 3) = msg.position_covariance[k];
  const GnssStatus status = gnssStatusFromNavSat(msg.status.status, cov, known);
  if (!known) {
    const double s = status == GnssStatus::Fixed   ? 0.03
                     : status == GnssStatus::Float ? 0.3
                                                   : 2.0;
    cov = Eigen::Vector3d(s * s, s * s, 4 * s * s).asDiagonal();
  } else if (!cov.allFinite() || cov(0, 0) < 0 || cov(1, 1) < 0 || cov(2, 2) < 0) {
    throw std::runtime_error(where + ": position_covariance is not a covariance");
  }
  try {
    return enu.toFix(stamp, lla, cov, status);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
}

std::optional<ImuSample>
imuToSample(const sensor_msgs::Imu& msg, double stamp, const std::string& where)
{
  if (msg.orientation_covariance[0] == -1.0)
    return std::nullopt;
  const Eigen::Quaterniond q(
      msg.orientation.w, msg.orientation.x, msg.orientation.y, msg.orientation.z);
  if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > 1e-3)
    throw std::runtime_error(where + ": orientation is not a unit quaternion (norm "
                             + std::to_string(q.norm()) + ")");
  ImuSample s;
  s.stamp = stamp;
  s.orientation = q.normalized();
  for (int k = 0; k < 3; ++k) {
    const double var = msg.orientation_covariance[4 * k];
    if (std::isfinite(var) && var > 0)
      s.rpy_stddev[k] = std::sqrt(var);
  }
  return s;
}

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
