#include <pcl_penalty_icp/mapper/mahalanobis_gate.h>

#include <Eigen/Cholesky>

#include <cmath>
#include <stdexcept>
#include <string>

namespace pcl_penalty_icp {
namespace mapper {

MahalanobisGate::MahalanobisGate(double sigmas, int evidence)
: sigmas_(sigmas)
, evidence_(evidence > 0 ? static_cast<std::size_t>(evidence) : 0)
{
  if (!std::isfinite(sigmas) || !(sigmas > 0.0))
    throw std::invalid_argument("gate sigmas must be finite and > 0 (got "
                                + std::to_string(sigmas) + ")");
  if (evidence < 1)
    throw std::invalid_argument("gate evidence must be >= 1 (got "
                                + std::to_string(evidence) + ")");
}

GateDecision
MahalanobisGate::test(const Innovation& innovation)
{
  if (inside(innovation.mahalanobis_squared)) {
    rejected_.clear();
    return GateDecision::Accepted;
  }
  if (!std::isfinite(innovation.mahalanobis_squared) || !innovation.nu.allFinite())
    return GateDecision::Rejected; // no usable covariance: never evidence
  rejected_.push_back(innovation);
  while (rejected_.size() > evidence_)
    rejected_.pop_front();
  if (rejected_.size() < evidence_)
    return GateDecision::Rejected;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Innovation& r : rejected_)
    mean += r.nu;
  mean /= static_cast<double>(rejected_.size());
  for (const Innovation& r : rejected_) {
    const Eigen::Vector3d d = r.nu - mean;
    const Eigen::LLT<Eigen::Matrix3d> llt(r.S);
    if (llt.info() != Eigen::Success || !inside(d.dot(llt.solve(d))))
      return GateDecision::Rejected;
  }
  rejected_.clear();
  return GateDecision::AcceptedOnEvidence;
}

} // namespace mapper
} // namespace pcl_penalty_icp
