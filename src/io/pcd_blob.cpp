#include "pcd_check.h"
#include "text_table.h"

#include <pcl/PCLPointField.h>
#include <pcl/common/io.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

namespace {

double
readValue(const std::uint8_t* p, std::uint8_t type)
{
  using F = pcl::PCLPointField;
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof(v));
    return static_cast<double>(v);
  };
  switch (type) {
  case F::INT8:
    return get(std::int8_t{});
  case F::UINT8:
  case F::BOOL:
    return get(std::uint8_t{});
  case F::INT16:
    return get(std::int16_t{});
  case F::UINT16:
    return get(std::uint16_t{});
  case F::INT32:
    return get(std::int32_t{});
  case F::UINT32:
    return get(std::uint32_t{});
  case F::FLOAT32:
    return get(float{});
  case F::INT64:
    return get(std::int64_t{});
  case F::UINT64:
    return get(std::uint64_t{});
  default:
    return get(double{});
  }
}

} // namespace

void
blobToScan(const pcl::PCLPointCloud2& blob,
           const std::string& path,
           double max_abs_coordinate,
           pcl::PointCloud<pcl::PointXYZI>& scan,
           std::vector<float>& point_time)
{
  const std::uint64_t n = static_cast<std::uint64_t>(blob.width) * blob.height;
  if (blob.point_step == 0 || blob.data.size() != n * blob.point_step)
    throw std::runtime_error(path + ": broken PCD file: PCL read "
                             + std::to_string(blob.data.size()) + " bytes for "
                             + std::to_string(n) + " points of "
                             + std::to_string(blob.point_step) + " bytes");
  const pcl::PCLPointField* f[5] = {nullptr, nullptr, nullptr, nullptr, nullptr};
  static const char* names[5] = {"x", "y", "z", "intensity", "t"};
  // Point time fields as drivers name them (the first one present is used), as in
  // the PointCloud2 conversion: s when floating point, ns when integral (Ouster).
  static const char* time_names[] = {"t", "time", "timestamp", "offset_time"};
  for (const auto& field : blob.fields) {
    const std::uint64_t size = pcl::getFieldSize(field.datatype);
    if (size == 0 || std::uint64_t{field.offset} + size > blob.point_step)
      throw std::runtime_error(path + ": broken PCD file: field '" + field.name
                               + "' lies outside a point");
    for (int k = 0; k < 4; ++k)
      if (field.name == names[k] && !f[k])
        f[k] = &field;
  }
  for (const char* name : time_names)
    for (const auto& field : blob.fields)
      if (!f[4] && field.name == name)
        f[4] = &field;
  const bool integral_time = f[4] && f[4]->datatype != pcl::PCLPointField::FLOAT32
                             && f[4]->datatype != pcl::PCLPointField::FLOAT64;
  const double time_scale = integral_time ? 1e-9 : 1.0;
  for (int k = 0; k < 3; ++k)
    if (!f[k])
      throw std::runtime_error(path + ": PCD has no field '" + names[k] + "'");
  scan.clear();
  scan.resize(static_cast<std::size_t>(n));
  point_time.assign(f[4] ? static_cast<std::size_t>(n) : 0, 0.f);
  bool dense = true;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = blob.data.data() + i * blob.point_step;
    double v[5] = {0, 0, 0, 0, 0};
    for (int k = 0; k < 5; ++k)
      if (f[k])
        v[k] = readValue(p + f[k]->offset, f[k]->datatype);
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(v[k]))
        dense = false;
      else if (!(std::abs(v[k]) <= max_abs_coordinate))
        throw std::runtime_error(path + ": point " + std::to_string(i) + " has "
                                 + names[k] + " = " + formatDouble(v[k])
                                 + ", beyond the plausible "
                                 + formatDouble(max_abs_coordinate) + " m");
    }
    if (f[4] && !std::isfinite(v[4]))
      throw std::runtime_error(path + ": point " + std::to_string(i)
                               + " has a non-finite time " + f[4]->name);
    auto& q = scan[i];
    q.x = static_cast<float>(v[0]);
    q.y = static_cast<float>(v[1]);
    q.z = static_cast<float>(v[2]);
    q.intensity = static_cast<float>(v[3]);
    if (f[4])
      point_time[i] = static_cast<float>(v[4] * time_scale);
  }
  scan.width = blob.width;
  scan.height = blob.height;
  scan.is_dense = dense;
}

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
