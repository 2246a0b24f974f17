/**
 * \file map_anchor.h
 * \brief Where the map lies in ENU: the offset of the map frame estimated from the
 *        GNSS fixes of the first metres instead of the first fix alone.
 */
#pragma once

#include <Eigen/Core>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief out = C^-1; false when C is not finite and positive-definite (the weight of
 * a fix in the anchor's and the alignment's weighted means). */
bool informationOf(const Eigen::Matrix3d& covariance, Eigen::Matrix3d& out);

/** \brief The offset o of the map frame in ENU (p_enu = p_map + o) while the map is
 * young.
 *
 * Each accepted fix is an observation of o: fix (ENU) - antenna position (map frame,
 * from the registered pose), with covariance C = the fix's plus the antenna
 * position's (the caller sums them: a prediction with an unknown velocity tells
 * nothing). The estimate is the
 * covariance-weighted mean sum(C^-1)^-1 sum(C^-1 r); the first scan's pose is its
 * first fix, so that fix contributes r = 0 (o = 0 until better fixes arrive). After
 * `window` metres of travel the estimate is frozen: the map has drifted by then and
 * a rigid shift would no longer describe it. */
class MapAnchor
{
public:
  /** \param window m of travel (<= 0: never estimated, o = 0). */
  explicit MapAnchor(double window);

  /** \brief True while the travelled distance is below the window. */
  bool
  active() const
  {
    return travelled_ < window_;
  }
  /** \brief Adds one observation (ignored when C is not positive-definite). */
  void add(const Eigen::Vector3d& fix_enu,
           const Eigen::Matrix3d& covariance,
           const Eigen::Vector3d& antenna_map);
  /** \brief The estimate with one more observation, which is not kept. */
  Eigen::Vector3d estimateWith(const Eigen::Vector3d& fix_enu,
                               const Eigen::Matrix3d& covariance,
                               const Eigen::Vector3d& antenna_map) const;
  /** \brief The estimate; `otherwise` while there is no observation. */
  Eigen::Vector3d estimate(const Eigen::Vector3d& otherwise) const;
  /** \brief Counts travelled distance (m, >= 0). */
  void
  travel(double metres)
  {
    travelled_ += metres;
  }

private:
  double window_;
  double travelled_ = 0.0;
  Eigen::Matrix3d information_ = Eigen::Matrix3d::Zero(); ///< sum C^-1
  Eigen::Vector3d weighted_ = Eigen::Vector3d::Zero();    ///< sum C^-1 r
};

} // namespace mapper
} // namespace pcl_penalty_icp
