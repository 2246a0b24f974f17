/**
 * \file mahalanobis_gate.h
 * \brief The one outlier test of the prior: a measurement is used when its innovation
 *        lies within `sigmas` Mahalanobis distance of the prediction, or when enough
 *        consecutive rejected ones agree with each other that the prediction, not the
 *        measurements, is what jumped.
 */
#pragma once

#include <pcl_penalty_icp/mapper/pose_filter.h>

#include <deque>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief What the gate decided for one measurement. */
enum class GateDecision {
  Accepted,          ///< within the gate
  Rejected,          ///< an outlier (so far)
  AcceptedOnEvidence ///< outside, but the last `evidence` rejections agree: a real jump
};

/** \brief Mahalanobis gate d^2 = nu^T S^-1 nu <= sigmas^2, with the evidence rule.
 *
 * A measurement outside the gate is rejected. The rejected innovations of a stream are
 * kept (consecutive ones: an accepted measurement clears them). When `evidence` of
 * them in a row agree with their mean, each within the gate of its own S
 * ((nu_i - mean)^T S_i^-1 (nu_i - mean) <= sigmas^2), the prediction moved, not the
 * measurements (a float fix turning RTK, the map's offset after a degraded stretch):
 * the last one is AcceptedOnEvidence and the caller widens the filter's uncertainty
 * by the jump (PoseFilter::acceptJump). Scattered outliers (multipath) never agree
 * and stay rejected. */
class MahalanobisGate
{
public:
  /** \throws std::invalid_argument unless sigmas is finite and > 0 and evidence >= 1.
   */
  MahalanobisGate(double sigmas, int evidence);

  /** \brief Within the gate (memoryless: for registrations). */
  bool
  inside(double mahalanobis_squared) const
  {
    return mahalanobis_squared <= sigmas_ * sigmas_;
  }

  /** \brief The decision for the next measurement of the stream (for fixes). */
  GateDecision test(const Innovation& innovation);

  /** \brief Consecutive rejections so far. */
  std::size_t
  rejectedInRow() const
  {
    return rejected_.size();
  }
  /** \brief Forgets the rejections (e.g. when the map frame moved). */
  void
  clear()
  {
    rejected_.clear();
  }

private:
  double sigmas_;
  std::size_t evidence_;
  std::deque<Innovation> rejected_;
};

} // namespace mapper
} // namespace pcl_penalty_icp
