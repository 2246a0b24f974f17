#include <pcl_penalty_icp/io/penalty_file.h>

#include "text_table.h"

#include <Eigen/Cholesky>

#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {

std::vector<PenaltyRecord>
readPenaltyFile(const std::string& path)
{
  static const char* names[] = {"qx",
                                "qy",
                                "qz",
                                "px",
                                "py",
                                "pz",
                                "c_xx",
                                "c_xy",
                                "c_xz",
                                "c_yy",
                                "c_yz",
                                "c_zz"};
  std::vector<PenaltyRecord> out;
  for (const auto& line : detail::readTextLines(path)) {
    const std::string where = detail::at(path, line.number);
    const auto f = detail::splitFields(line.text, ' ');
    if (f.size() != 12)
      throw std::runtime_error(where
                               + ": expected 12 numbers (q, p, covariance upper "
                                 "triangle), found "
                               + std::to_string(f.size()) + " fields");
    double v[12];
    for (int k = 0; k < 12; ++k)
      v[k] = detail::parseDouble(f[k], where, names[k]);
    PenaltyRecord r;
    r.point_map << v[0], v[1], v[2];
    r.point_scan << v[3], v[4], v[5];
    r.covariance << v[6], v[7], v[8], v[7], v[9], v[10], v[8], v[10], v[11];
    // A covariance is symmetric positive definite: its Cholesky factor exists.
    if (r.covariance.llt().info() != Eigen::Success || !(v[6] > 0) || !(v[9] > 0)
        || !(v[11] > 0))
      throw std::runtime_error(where
                               + ": the covariance is not positive definite (variances "
                                 "must be > 0 and correlations within 1)");
    r.where = where;
    out.push_back(r);
  }
  return out;
}

} // namespace io
} // namespace pcl_penalty_icp
