/**
 * \file route.h
 * \brief The closed loop the platform follows, made of legs with their own
 *        surroundings (tree density, trail clearing), speed and roughness.
 */
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace sim {

/** \brief One stretch of the route. The heading turns uniformly by `turn_deg` over the
 * leg (a constant-curvature arc; 0 = straight). */
struct RouteLeg
{
  std::string label = "trail";
  double length_m = 50.0;
  double turn_deg = 0.0;               ///< heading change over the leg (left positive)
  double speed_mps = 1.0;              ///< cruise speed on this leg
  bool snowmobile = false;             ///< towed by a snowmobile (else pulled by hand)
  double stems_per_ha = 0.0;           ///< tree density beside this leg
  double clearing_half_width_m = 2.0;  ///< no trunk closer than this to the route
  double corridor_half_width_m = 40.0; ///< no tree farther than this from the route
  double roughness = 0.0;              ///< 0..1: density of 0.3-0.5 m snow bumps
};

/** \brief A standstill of `duration_s` seconds when the platform reaches `at_m`. */
struct RouteStop
{
  double at_m = 0.0;
  double duration_s = 10.0;
};

/** \brief One sample of the route centre line. */
struct RouteSample
{
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double heading = 0.0; ///< rad, ENU (0 = east, counter-clockwise)
  double s = 0.0;       ///< arc length from the start, m
  int leg = 0;
};

/** \brief The centre line sampled every `step` metres, closed into a loop: the
 * integration's end gap is spread linearly along the length so it ends where it
 * started. Legs are validated (std::invalid_argument with a clear message). */
class Route
{
public:
  Route(const std::vector<RouteLeg>& legs,
        double start_heading_rad = 0.0,
        double step = 0.25);

  /** \brief Throws std::invalid_argument describing the first problem of `legs`. */
  static void validate(const std::vector<RouteLeg>& legs);

  double
  length() const
  {
    return samples_.back().s;
  }
  const std::vector<RouteSample>&
  samples() const
  {
    return samples_;
  }
  const std::vector<RouteLeg>&
  legs() const
  {
    return legs_;
  }
  /** \brief Interpolated sample at arc length s (clamped to [0, length]). */
  RouteSample at(double s) const;
  /** \brief Arc length at which leg k starts / ends. */
  double
  legStart(std::size_t k) const
  {
    return leg_start_[k];
  }
  double
  legEnd(std::size_t k) const
  {
    return leg_start_[k + 1];
  }
  /** \brief The leg containing arc length s. */
  int legAt(double s) const;

private:
  std::vector<RouteLeg> legs_;
  std::vector<RouteSample> samples_;
  std::vector<double> leg_start_;
};

} // namespace sim
} // namespace pcl_penalty_icp
