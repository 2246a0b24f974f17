#include <pcl_penalty_icp/mapper/mapper_config.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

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

} // namespace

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

void
MapperConfig::validate() const
{
  auto show = [](double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
  };
  auto bad = [&](const std::string& name, const std::string& rule, double got) {
    throw std::invalid_argument("MapperConfig: " + name + " must be " + rule + " (got "
                                + show(got) + ")");
  };
  auto positive = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0))
      bad(name, "finite and > 0", v);
  };
  // Closed interval; also refuses NaN.
  auto within = [&](double v, const char* name, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      bad(name, "in [" + show(lo) + ", " + show(hi) + "]", v);
  };
  auto finite = [&](double v, const char* name, const char* meaning) {
    if (!std::isfinite(v))
      bad(name, std::string("finite (") + meaning + ")", v);
  };
  // Lengths in m. The lower bounds keep the voxel and tile grids within memory (a
  // grid of 1 mm cells over a 100 m scan is already 10^15 cells of hash keys).
  within(max_range, "max_range", 1e-3, 1e4);
  within(min_range, "min_range", 0.0, max_range);
  if (!(min_range < max_range))
    bad("min_range", "< max_range (" + show(max_range) + ")", min_range);
  within(voxel_leaf, "voxel_leaf", 1e-3, 1e3);
  within(epsilon, "epsilon", 1e-3, 1e3);
  finite(r_max, "r_max", "<= 0 for the whole map");
  within(target_leaf, "target_leaf", 1e-2, 1e3);
  within(tile_size, "tile_size", 2.0 * target_leaf, 1e5);
  within(rebuild_distance, "rebuild_distance", 0.0, 1e6);
  within(rebuild_max_scans, "rebuild_max_scans", 1, 1e6);
  // Every Gaussian query block holds k neighbours per point: a k of millions asks for
  // gigabytes per thread.
  within(gaussian_k, "gaussian_k", 3, kMaxGaussianK);
  within(gaussian_min_neighbours, "gaussian_min_neighbours", 3, gaussian_k);
  within(gaussian_radius, "gaussian_radius", 1e-3, 1e3);
  within(icp_max_iterations, "icp_max_iterations", 1, 10000);
  // >= 1 cm: the cut map's grid cells are twice it, and cell coordinates of a map
  // (50 km) must fit an int.
  within(icp_max_correspondence_distance, "icp_max_correspondence_distance", 1e-2, 1e3);
  positive(icp_translation_epsilon, "icp_translation_epsilon");
  positive(icp_rotation_epsilon, "icp_rotation_epsilon");
  if (!(std::isfinite(scale) && scale >= 0.0))
    bad("scale", "finite and >= 0 (0: from the cut map)", scale);
  positive(robust_kernel.scale, "robust_kernel.scale");
  positive(heading_estimation_distance, "heading_estimation_distance");
  positive(moving_speed, "moving_speed");
  positive(heading_track_segment, "heading_track_segment");
  within(heading_correction_gain, "heading_correction_gain", 0.0, 1.0);
  positive(prior_gnss_max_sigma, "prior_gnss_max_sigma");
  positive(prior_accel_sigma, "prior_accel_sigma");
  positive(gnss_error_correlation_s, "gnss_error_correlation_s");
  positive(gnss_gate_sigmas, "gnss_gate_sigmas");
  within(gnss_gate_max_rejections, "gnss_gate_max_rejections", 1, 1e6);
  finite(map_anchor_distance, "map_anchor_distance", "<= 0: anchor on the first fix");
  positive(attitude.gravity_arm, "attitude.gravity_arm");
  positive(attitude.heading_arm, "attitude.heading_arm");
  positive(attitude.roll_pitch_stddev, "attitude.roll_pitch_stddev");
  positive(attitude.heading_stddev, "attitude.heading_stddev");
  positive(gnss_covariance_scale, "gnss_covariance_scale");
  try {
    parallelism.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("MapperConfig: parallelism: ") + e.what());
  }
  within(static_cast<double>(min_correspondences), "min_correspondences", 0, 1e9);
  within(min_correspondence_ratio, "min_correspondence_ratio", 0.0, 1.0);
  positive(fallback_max_translation, "fallback_max_translation");
  positive(fallback_max_rotation_deg, "fallback_max_rotation_deg");
  within(static_cast<double>(min_scan_points), "min_scan_points", 0, 1e9);
}

namespace {

/// One YAML key: how to read it into the config and how to print it.
struct Field
{
  std::function<void(MapperConfig&, const YAML::Node&)> read;
  std::function<std::string(const MapperConfig&)> write;
};

template <typename T>
Field
field(T MapperConfig::*member)
{
  return {[member](MapperConfig& c, const YAML::Node& n) { c.*member = n.as<T>(); },
          [member](const MapperConfig& c) {
            std::ostringstream os;
            os.precision(17);
            os << std::boolalpha << c.*member;
            return os.str();
          }};
}

template <typename T>
Field
attitudeField(T AttitudePenaltyConfig::*member)
{
  return {[member](MapperConfig& c, const YAML::Node& n) {
            c.attitude.*member = n.as<T>();
          },
          [member](const MapperConfig& c) {
            std::ostringstream os;
            os.precision(17);
            os << std::boolalpha << c.attitude.*member;
            return os.str();
          }};
}

template <typename T>
Field
parallelismField(T Parallelism::*member)
{
  return {[member](MapperConfig& c, const YAML::Node& n) {
            c.parallelism.*member = n.as<T>();
          },
          [member](const MapperConfig& c) {
            std::ostringstream os;
            os << c.parallelism.*member;
            return os.str();
          }};
}

const std::map<std::string, Field>&
fields()
{
  static const std::map<std::string, Field> f = [] {
    std::map<std::string, Field> m;
    m["mode"] = {[](MapperConfig& c, const YAML::Node& n) {
                   c.mode = parseMapperMode(n.as<std::string>());
                 },
                 [](const MapperConfig& c) { return toString(c.mode); }};
    m["cost_mode"] = {[](MapperConfig& c, const YAML::Node& n) {
                        c.cost_mode = parseCostMode(n.as<std::string>());
                      },
                      [](const MapperConfig& c) { return costModeName(c.cost_mode); }};
    m["min_range"] = field(&MapperConfig::min_range);
    m["max_range"] = field(&MapperConfig::max_range);
    m["voxel_leaf"] = field(&MapperConfig::voxel_leaf);
    m["deskew"] = field(&MapperConfig::deskew);
    m["deskew_use_imu"] = field(&MapperConfig::deskew_use_imu);
    m["epsilon"] = field(&MapperConfig::epsilon);
    m["r_max"] = field(&MapperConfig::r_max);
    m["target_leaf"] = field(&MapperConfig::target_leaf);
    m["tile_size"] = field(&MapperConfig::tile_size);
    m["map_index"] = {[](MapperConfig& c, const YAML::Node& n) {
                        c.map_index = parseMapIndex(n.as<std::string>());
                      },
                      [](const MapperConfig& c) { return toString(c.map_index); }};
    m["rebuild_distance"] = field(&MapperConfig::rebuild_distance);
    m["rebuild_max_scans"] = field(&MapperConfig::rebuild_max_scans);
    m["gaussian_k"] = field(&MapperConfig::gaussian_k);
    m["gaussian_radius"] = field(&MapperConfig::gaussian_radius);
    m["gaussian_min_neighbours"] = field(&MapperConfig::gaussian_min_neighbours);
    m["icp_max_iterations"] = field(&MapperConfig::icp_max_iterations);
    m["icp_stop_when_objective_rises"]
        = field(&MapperConfig::icp_stop_when_objective_rises);
    m["icp_max_correspondence_distance"]
        = field(&MapperConfig::icp_max_correspondence_distance);
    m["icp_translation_epsilon"] = field(&MapperConfig::icp_translation_epsilon);
    m["icp_rotation_epsilon"] = field(&MapperConfig::icp_rotation_epsilon);
    m["scale"] = field(&MapperConfig::scale);
    m["heading_estimation_distance"]
        = field(&MapperConfig::heading_estimation_distance);
    m["moving_speed"] = field(&MapperConfig::moving_speed);
    m["heading_track_segment"] = field(&MapperConfig::heading_track_segment);
    m["heading_correction_gain"] = field(&MapperConfig::heading_correction_gain);
    m["prior_gnss_max_sigma"] = field(&MapperConfig::prior_gnss_max_sigma);
    m["prior_accel_sigma"] = field(&MapperConfig::prior_accel_sigma);
    m["gnss_error_correlation_s"] = field(&MapperConfig::gnss_error_correlation_s);
    m["gnss_gate_sigmas"] = field(&MapperConfig::gnss_gate_sigmas);
    m["gnss_gate_max_rejections"] = field(&MapperConfig::gnss_gate_max_rejections);
    m["map_anchor_distance"] = field(&MapperConfig::map_anchor_distance);
    m["gnss_covariance_scale"] = field(&MapperConfig::gnss_covariance_scale);
    m["min_correspondences"] = field(&MapperConfig::min_correspondences);
    m["min_correspondence_ratio"] = field(&MapperConfig::min_correspondence_ratio);
    m["fallback_max_translation"] = field(&MapperConfig::fallback_max_translation);
    m["fallback_max_rotation_deg"] = field(&MapperConfig::fallback_max_rotation_deg);
    m["min_scan_points"] = field(&MapperConfig::min_scan_points);
    m["attitude.gravity_arm"] = attitudeField(&AttitudePenaltyConfig::gravity_arm);
    m["attitude.heading_arm"] = attitudeField(&AttitudePenaltyConfig::heading_arm);
    m["attitude.roll_pitch_stddev"]
        = attitudeField(&AttitudePenaltyConfig::roll_pitch_stddev);
    m["attitude.heading_stddev"]
        = attitudeField(&AttitudePenaltyConfig::heading_stddev);
    m["attitude.correlated"] = attitudeField(&AttitudePenaltyConfig::correlated);
    m["parallelism.threads"] = parallelismField(&Parallelism::threads);
    m["parallelism.min_points_for_threads_gaussians"]
        = parallelismField(&Parallelism::min_points_for_threads_gaussians);
    m["parallelism.min_points_for_threads_search"]
        = parallelismField(&Parallelism::min_points_for_threads_search);
    m["parallelism.min_pairs_for_threads_accumulation"]
        = parallelismField(&Parallelism::min_pairs_for_threads_accumulation);
    m["robust_kernel.type"]
        = {[](MapperConfig& c, const YAML::Node& n) {
             c.robust_kernel.type = parseRobustKernelType(n.as<std::string>());
           },
           [](const MapperConfig& c) { return toString(c.robust_kernel.type); }};
    m["robust_kernel.scale"] = {[](MapperConfig& c, const YAML::Node& n) {
                                  c.robust_kernel.scale = n.as<double>();
                                },
                                [](const MapperConfig& c) {
                                  std::ostringstream os;
                                  os << c.robust_kernel.scale;
                                  return os.str();
                                }};
    return m;
  }();
  return f;
}

void
readMapping(const YAML::Node& node,
            const std::string& prefix,
            const std::string& path,
            MapperConfig& config)
{
  std::set<std::string> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar())
      throw std::runtime_error(path + ": a mapper config key must be a name");
    const std::string name = kv.first.as<std::string>();
    const std::string key = prefix + name;
    if (!seen.insert(name).second)
      throw std::runtime_error(path + ": mapper config key '" + key
                               + "' is given twice");
    const bool section
        = key == "attitude" || key == "robust_kernel" || key == "parallelism";
    if (section) {
      if (!kv.second.IsMap())
        throw std::runtime_error(path + ": mapper config key '" + key
                                 + "' must be a mapping of its sub-keys");
      readMapping(kv.second, key + ".", path, config);
      continue;
    }
    const auto it
        = name.find('.') == std::string::npos ? fields().find(key) : fields().end();
    if (it == fields().end())
      throw std::runtime_error(path + ": unknown mapper config key '" + key + "'");
    if (!kv.second.IsScalar())
      throw std::runtime_error(path + ": bad value for '" + key
                               + "': expected a single value");
    try {
      it->second.read(config, kv.second);
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": bad value for '" + key + "': " + e.what());
    }
  }
}

} // namespace

MapperConfig
loadMapperConfigYaml(const std::string& path)
{
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read mapper config: " + e.what());
  }
  MapperConfig config;
  // An empty file is more likely a truncated or wrong one than a request for the
  // defaults, which a run without --config gives.
  if (root.IsNull())
    throw std::runtime_error(path + ": mapper config is empty (no keys)");
  if (!root.IsMap())
    throw std::runtime_error(path + ": mapper config must be a YAML mapping");
  readMapping(root, "", path, config);
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return config;
}

std::string
toYaml(const MapperConfig& config)
{
  std::ostringstream os;
  std::string section;
  for (const auto& [key, f] : fields()) {
    const auto dot = key.find('.');
    if (dot == std::string::npos) {
      os << key << ": " << f.write(config) << "\n";
      continue;
    }
    const std::string head = key.substr(0, dot);
    if (head != section) {
      os << head << ":\n";
      section = head;
    }
    os << "  " << key.substr(dot + 1) << ": " << f.write(config) << "\n";
  }
  return os.str();
}

} // namespace mapper
} // namespace pcl_penalty_icp
