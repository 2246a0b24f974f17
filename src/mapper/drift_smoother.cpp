#include <pcl_penalty_icp/mapper/drift_smoother.h>

#include <Eigen/Cholesky>

namespace pcl_penalty_icp {
namespace mapper {

std::vector<Eigen::Vector3d>
smoothDrift(const std::vector<DriftEstimate>& filtered)
{
  const std::size_t n = filtered.size();
  std::vector<Eigen::Vector3d> s(n);
  if (n == 0)
    return s;
  s[n - 1] = filtered[n - 1].offset; // S2
  for (std::size_t k = n - 1; k-- > 0;) {
    const DriftEstimate& f = filtered[k];
    const Eigen::LLT<Eigen::Matrix3d> llt(filtered[k + 1].predicted_covariance);
    if (llt.info() != Eigen::Success || !f.covariance.allFinite()) {
      s[k] = f.offset;
      continue;
    }
    // S1: C = P (P^-)^-1, i.e. C^T = (P^-)^-1 P (both symmetric).
    const Eigen::Matrix3d C = llt.solve(f.covariance).transpose();
    s[k] = f.offset + C * (s[k + 1] - f.offset); // S2
  }
  return s;
}

} // namespace mapper
} // namespace pcl_penalty_icp
