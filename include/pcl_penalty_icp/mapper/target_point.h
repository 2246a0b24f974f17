/**
 * \file target_point.h
 * \brief One registration point of the map (one per `target_leaf` voxel) with its
 *        Gaussian stored in compressed form.
 */
#pragma once

#include <pcl_penalty_icp/target_gaussians.h>

#include <Eigen/Core>

#include <cstdint>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief Index of a registration point of the map (into LocalMap's target points). */
using TargetRef = std::uint32_t;

/** \brief No map point (end of a chain). */
constexpr std::uint32_t kNoPoint = 0xffffffffu;

/** \brief One registration point of the map in 32 bytes: the index of its map point
 * (the position), the chain of the map points in its voxel, and its Gaussian stored
 * compactly (eigenvectors as a 16-bit unit quaternion, float eigenvalues). The
 * Gaussian is computed from the registration points around it when it is part of a
 * cut map; it is final once computed from a full neighbourhood (k points), and
 * otherwise recomputed only once the registration points around it grew by a quarter
 * (see GaussianRefresh). */
struct TargetPoint
{
  /** \brief The map point (position) of this registration point. */
  std::uint32_t
  point() const
  {
    return point_and_final_ & ~kFinalBit;
  }
  /** \brief True once the Gaussian came from a full neighbourhood (never recomputed).
   */
  bool
  final() const
  {
    return (point_and_final_ & kFinalBit) != 0;
  }
  /** \brief True when a valid Gaussian is stored. */
  bool
  valid() const
  {
    return eigenvalues_[0] > 0.f;
  }
  /** \brief Stores `g` (invalid: cleared), marking it final or not. */
  void setGaussian(const PointGaussian& g, bool final);
  /** \brief The stored Gaussian (eigenvectors re-orthonormalised from the quaternion;
   * invalid when none is stored). */
  PointGaussian gaussian() const;
  /** \brief The surface normal n1 as stored: facing the side its point was seen from
   * (orientAsBefore). */
  Eigen::Vector3f sidedNormal() const;
  /** \brief The surface normal n1, oriented upwards (z >= 0). */
  Eigen::Vector3f normal() const;
  /** \brief l1 / (l1 + l2 + l3). */
  float
  curvature() const
  {
    return eigenvalues_[0] / (eigenvalues_[0] + eigenvalues_[1] + eigenvalues_[2]);
  }

  static constexpr std::uint32_t kFinalBit = 0x80000000u;
  static constexpr std::uint32_t kNever = 0xffffffffu;
  std::uint32_t point_and_final_ = 0;
  std::uint32_t head_ = kNoPoint; ///< last map point of its voxel (chain via next)
  /// Registration points counted around it when last computed (kNever: recompute).
  std::uint32_t computed_count_ = kNever;
  std::int16_t quaternion_[4] = {0, 0, 0, 0}; ///< x, y, z, w times 32767
  float eigenvalues_[3] = {0.f, 0.f, 0.f};    ///< 0: no valid Gaussian
};

/** \brief Orients a (re)computed Gaussian `g` of target point `tp` at `p`: like the
 * one `tp` stores, when it stores a valid one (the side the point was first seen
 * from), else towards `viewpoint` (the sensor that sees it now). */
void orientAsBefore(PointGaussian& g,
                    const TargetPoint& tp,
                    const Eigen::Vector3f& p,
                    const Eigen::Vector3f& viewpoint);

} // namespace mapper
} // namespace pcl_penalty_icp
