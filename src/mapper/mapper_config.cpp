// MapperConfig: the names of its enums, the checks of every part, and the table of
// the keys of the former flat layout. The YAML reader and writer:
// mapper_config_yaml.cpp.
#include "mapper_config_names.h"

#include <pcl_penalty_icp/mapper/mapper_config.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace mapper {

namespace detail {

std::string
lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  return s;
}

CostMode
parseCostMode(const std::string& name)
{
  const std::string n = lower(name);
  if (n == "point-to-plane" || n == "point_to_plane")
    return CostMode::PointToPlane;
  if (n == "point-to-gaussian" || n == "point_to_gaussian")
    return CostMode::PointToGaussian;
  if (n == "gaussian-to-gaussian" || n == "gaussian_to_gaussian")
    return CostMode::GaussianToGaussian;
  throw std::invalid_argument("unknown cost mode '" + name
                              + "' (point-to-plane, point-to-gaussian, "
                                "gaussian-to-gaussian)");
}

std::string
costModeName(CostMode mode)
{
  switch (mode) {
  case CostMode::PointToPlane:
    return "point-to-plane";
  case CostMode::PointToGaussian:
    return "point-to-gaussian";
  case CostMode::GaussianToGaussian:
    return "gaussian-to-gaussian";
  }
  return "point-to-plane";
}

} // namespace detail

using detail::lower;

MapIndex
parseMapIndex(const std::string& name)
{
  const std::string n = lower(name);
  if (n == "incremental")
    return MapIndex::Incremental;
  if (n == "rebuild")
    return MapIndex::Rebuild;
  throw std::invalid_argument("unknown map index '" + name
                              + "' (incremental, rebuild)");
}

std::string
toString(MapIndex index)
{
  return index == MapIndex::Rebuild ? "rebuild" : "incremental";
}

OutputDrift
parseOutputDrift(const std::string& name)
{
  const std::string n = lower(name);
  if (n == "none")
    return OutputDrift::None;
  if (n == "filtered")
    return OutputDrift::Filtered;
  if (n == "smoothed")
    return OutputDrift::Smoothed;
  if (n == "rigid")
    return OutputDrift::Rigid;
  throw std::invalid_argument("unknown output drift '" + name
                              + "' (none, filtered, smoothed, rigid)");
}

std::string
toString(OutputDrift drift)
{
  switch (drift) {
  case OutputDrift::Filtered:
    return "filtered";
  case OutputDrift::Smoothed:
    return "smoothed";
  case OutputDrift::Rigid:
    return "rigid";
  default:
    return "none";
  }
}

MapperMode
parseMapperMode(const std::string& name)
{
  const std::string n = lower(name);
  if (n == "prior")
    return MapperMode::Prior;
  if (n == "baseline")
    return MapperMode::Baseline;
  if (n == "penalty-gnss" || n == "penalty_gnss")
    return MapperMode::PenaltyGnss;
  if (n == "penalty")
    return MapperMode::Penalty;
  throw std::invalid_argument("unknown mapper mode '" + name
                              + "' (prior, baseline, penalty-gnss, penalty)");
}

std::string
toString(MapperMode mode)
{
  switch (mode) {
  case MapperMode::Prior:
    return "prior";
  case MapperMode::Baseline:
    return "baseline";
  case MapperMode::PenaltyGnss:
    return "penalty-gnss";
  case MapperMode::Penalty:
    return "penalty";
  }
  return "penalty";
}

namespace {

std::string
show(double v)
{
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

/// The checks of one part: each throws std::invalid_argument naming `section.key`.
class Checks
{
public:
  explicit Checks(const char* section)
  : section_(section)
  {}

  [[noreturn]] void
  bad(const char* name, const std::string& rule, double got) const
  {
    throw std::invalid_argument("MapperConfig: " + section_ + "." + name + " must be "
                                + rule + " (got " + show(got) + ")");
  }
  void
  positive(double v, const char* name) const
  {
    if (!(std::isfinite(v) && v > 0.0))
      bad(name, "finite and > 0", v);
  }
  /// Closed interval; also refuses NaN.
  void
  within(double v, const char* name, double lo, double hi) const
  {
    if (!(v >= lo && v <= hi))
      bad(name, "in [" + show(lo) + ", " + show(hi) + "]", v);
  }
  void
  finite(double v, const char* name, const char* meaning) const
  {
    if (!std::isfinite(v))
      bad(name, std::string("finite (") + meaning + ")", v);
  }

private:
  std::string section_;
};

} // namespace

// Lengths in m. The lower bounds keep the voxel and tile grids within memory (a grid of
// 1 mm cells over a 100 m scan is already 10^15 cells of hash keys).

void
ScanConfig::validate() const
{
  const Checks c("scan");
  c.within(max_range, "max_range", 1e-3, 1e4);
  c.within(min_range, "min_range", 0.0, max_range);
  if (!(min_range < max_range))
    c.bad("min_range", "< max_range (" + show(max_range) + ")", min_range);
  c.within(voxel_leaf, "voxel_leaf", 1e-3, 1e3);
  c.within(static_cast<double>(min_scan_points), "min_scan_points", 0, 1e9);
}

void
MapConfig::validate() const
{
  const Checks c("map");
  c.within(epsilon, "epsilon", 1e-3, 1e3);
  c.finite(r_max, "r_max", "<= 0 for the whole map");
  c.within(target_leaf, "target_leaf", 1e-2, 1e3);
  c.within(tile_size, "tile_size", 2.0 * target_leaf, 1e5);
  // Every Gaussian query block holds k neighbours per point: a k of millions asks for
  // gigabytes per thread.
  c.within(gaussian_k, "gaussian_k", 3, kMaxGaussianK);
  c.within(gaussian_min_neighbours, "gaussian_min_neighbours", 3, gaussian_k);
  c.within(gaussian_radius, "gaussian_radius", 1e-3, 1e3);
}

void
MapIndexConfig::validate() const
{
  const Checks c("map_index");
  c.within(rebuild_distance, "rebuild_distance", 0.0, 1e6);
  c.within(rebuild_max_scans, "rebuild_max_scans", 1, 1e6);
}

void
IcpConfig::validate() const
{
  const Checks c("icp");
  c.within(max_iterations, "max_iterations", 1, 10000);
  // >= 1 cm: the cut map's grid cells are twice it, and cell coordinates of a map
  // (50 km) must fit an int.
  c.within(max_correspondence_distance, "max_correspondence_distance", 1e-2, 1e3);
  c.positive(translation_epsilon, "translation_epsilon");
  c.positive(rotation_epsilon, "rotation_epsilon");
  if (!(std::isfinite(scale) && scale >= 0.0))
    c.bad("scale", "finite and >= 0 (0: from the cut map)", scale);
  c.positive(robust_kernel.scale, "robust_kernel.scale");
  try {
    information.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("MapperConfig: icp.information: ")
                                + e.what());
  }
}

void
PriorConfig::validate() const
{
  const Checks c("prior");
  c.positive(heading_estimation_distance, "heading_estimation_distance");
  c.positive(moving_speed, "moving_speed");
  c.positive(heading_track_segment, "heading_track_segment");
  c.within(heading_observation_sigma, "heading_observation_sigma", 1e-6, 1.0);
  c.within(heading_offset_walk, "heading_offset_walk", 0.0, 1.0);
  c.positive(accel_sigma, "accel_sigma");
  c.within(accel_sigma_min, "accel_sigma_min", 1e-3, accel_sigma);
  c.within(initial_velocity_sigma, "initial_velocity_sigma", 1e-3, 1e3);
  c.within(map_drift_sigma, "map_drift_sigma", 1e-6, 10.0);
  c.within(imu_rotation_rate_sigma, "imu_rotation_rate_sigma", 1e-6, 10.0);
  c.within(angular_accel_sigma, "angular_accel_sigma", 1e-6, 1e3);
  c.within(registration_sigma, "registration_sigma", 1e-4, 100.0);
  c.within(registration_rotation_sigma, "registration_rotation_sigma", 1e-6, 1.0);
  c.finite(map_anchor_distance, "map_anchor_distance", "<= 0: anchor on the first fix");
}

void
GateConfig::validate() const
{
  const Checks c("gate");
  c.positive(sigmas, "sigmas");
  c.within(evidence, "evidence", 1, 1e6);
}

void
PenaltiesConfig::validate() const
{
  const Checks c("penalties");
  c.positive(attitude.gravity_arm, "attitude.gravity_arm");
  c.positive(attitude.heading_arm, "attitude.heading_arm");
  c.positive(attitude.roll_pitch_stddev, "attitude.roll_pitch_stddev");
  c.positive(attitude.heading_stddev, "attitude.heading_stddev");
  c.positive(gnss_covariance_scale, "gnss_covariance_scale");
}

void
FallbackConfig::validate() const
{
  const Checks c("fallback");
  c.within(static_cast<double>(min_correspondences), "min_correspondences", 0, 1e9);
  c.within(min_correspondence_ratio, "min_correspondence_ratio", 0.0, 1.0);
  c.positive(max_translation, "max_translation");
}

void
MapperConfig::validate() const
{
  scan.validate();
  map.validate();
  map_index.validate();
  icp.validate();
  prior.validate();
  gate.validate();
  penalties.validate();
  fallback.validate();
  try {
    parallelism.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("MapperConfig: parallelism: ") + e.what());
  }
  // No rule spans two parts: each part's bounds hold whatever the others are.
}

const std::vector<MovedConfigKey>&
movedMapperConfigKeys()
{
  // The one table of the flat layout: every former member name but `mode` and
  // `parallelism`, in the former member order.
  static const std::vector<MovedConfigKey> table = {
      {"min_range", "scan.min_range"},
      {"max_range", "scan.max_range"},
      {"voxel_leaf", "scan.voxel_leaf"},
      {"deskew", "scan.deskew"},
      {"deskew_use_imu", "scan.deskew_use_imu"},
      {"epsilon", "map.epsilon"},
      {"r_max", "map.r_max"},
      {"target_leaf", "map.target_leaf"},
      {"tile_size", "map.tile_size"},
      {"map_index", "map_index.type"},
      {"rebuild_distance", "map_index.rebuild_distance"},
      {"rebuild_max_scans", "map_index.rebuild_max_scans"},
      {"gaussian_k", "map.gaussian_k"},
      {"gaussian_radius", "map.gaussian_radius"},
      {"gaussian_min_neighbours", "map.gaussian_min_neighbours"},
      {"icp_max_iterations", "icp.max_iterations"},
      {"icp_max_correspondence_distance", "icp.max_correspondence_distance"},
      {"icp_translation_epsilon", "icp.translation_epsilon"},
      {"icp_rotation_epsilon", "icp.rotation_epsilon"},
      {"icp_stop_when_objective_rises", "icp.stop_when_objective_rises"},
      {"cost_mode", "icp.cost_mode"},
      {"scale", "icp.scale"},
      {"robust_kernel", "icp.robust_kernel"},
      {"heading_estimation_distance", "prior.heading_estimation_distance"},
      {"moving_speed", "prior.moving_speed"},
      {"heading_track_segment", "prior.heading_track_segment"},
      {"heading_correction_gain",
       "",
       "the heading offset is refined with a Kalman gain "
       "(prior.heading_observation_sigma, "
       "prior.heading_offset_walk)"},
      {"prior_gnss_max_sigma",
       "",
       "every fix is used through its covariance; outliers are the gate's "
       "(gate.sigmas)"},
      {"prior_accel_sigma", "prior.accel_sigma"},
      {"gnss_error_correlation_s",
       "",
       "the prior is one filter (prior.accel_sigma, prior.map_drift_sigma), no GNSS "
       "increments"},
      {"gnss_gate_sigmas", "gate.sigmas"},
      {"gnss_gate_max_rejections", "gate.evidence"},
      {"map_anchor_distance", "prior.map_anchor_distance"},
      {"attitude", "penalties.attitude"},
      {"gnss_covariance_scale", "penalties.gnss_covariance_scale"},
      {"min_correspondences", "fallback.min_correspondences"},
      {"min_correspondence_ratio", "fallback.min_correspondence_ratio"},
      {"fallback_max_translation", "fallback.max_translation"},
      {"fallback_max_rotation_deg",
       "",
       "registrations are judged by the gate (gate.sigmas, prior.registration_sigma)"},
      {"min_scan_points", "scan.min_scan_points"},
  };
  return table;
}

} // namespace mapper
} // namespace pcl_penalty_icp
