/**
 * \file drift_smoother.h
 * \brief The map's drift from ENU over a run, smoothed backwards (Rauch-Tung-Striebel
 *        on the random walk of the filter's map offset b, equations S1-S2).
 */
#pragma once

#include <Eigen/Core>

#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief The filter's estimate of where the map frame lies in ENU at one scan: o, the
 * map offset plus the filter's b (p_enu = p_map + o), after the scan's measurements,
 * with b's covariance then and after the scan's prediction (before its measurements).
 */
struct DriftEstimate
{
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d predicted_covariance = Eigen::Matrix3d::Zero();
};

/** \brief The offsets given every scan's measurements, earlier and later (a smoother,
 * where the filter gave each scan only the measurements up to it). b is a random walk
 * (PoseFilter F2: its prediction keeps the mean and adds Q), so with filtered o_k, P_k
 * and predicted covariance P^-_k+1 = P_k + Q_k:
 *
 * (S1) C_k = P_k (P^-_k+1)^-1
 * (S2) s_n = o_n;  s_k = o_k + C_k (s_k+1 - o_k)
 *
 * A predicted covariance that is not positive-definite (b exact, e.g. before the first
 * fix) gives C_k = 0: s_k = o_k. The last offset is the filter's. */
std::vector<Eigen::Vector3d> smoothDrift(const std::vector<DriftEstimate>& filtered);

} // namespace mapper
} // namespace pcl_penalty_icp
