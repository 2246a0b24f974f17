// The YAML reader and writer of MapperConfig: one section per part, the keys of the
// former flat layout refused with their new names (movedMapperConfigKeys()).
#include "mapper_config_names.h"

#include <pcl_penalty_icp/mapper/mapper_config.h>

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

/// One YAML key: how to read it into the config and how to print it.
struct Field
{
  std::function<void(MapperConfig&, const YAML::Node&)> read;
  std::function<std::string(const MapperConfig&)> write;
};

/// A number or a bool at get(config) (get: a generic lambda returning a reference, so
/// that it serves the const config of write and the config of read).
template <typename Get>
Field
value(Get get)
{
  return {[get](MapperConfig& c, const YAML::Node& n) {
            auto& v = get(c);
            v = n.as<std::decay_t<decltype(v)>>();
          },
          [get](const MapperConfig& c) {
            std::ostringstream os;
            os.precision(17);
            os << std::boolalpha << get(c);
            return os.str();
          }};
}

/// A value written as a name: parse(std::string) reads it, name(value) writes it.
template <typename Get, typename Parse, typename Name>
Field
named(Get get, Parse parse, Name name)
{
  return {[get, parse](MapperConfig& c, const YAML::Node& n) {
            get(c) = parse(n.as<std::string>());
          },
          [get, name](const MapperConfig& c) { return name(get(c)); }};
}

using FieldList = std::vector<std::pair<std::string, Field>>;

/// Every key, dotted (`section.key`, `section.sub.key`), in the order of the members:
/// toYaml writes them so, each section's keys together.
const FieldList&
fieldList()
{
  static const FieldList f = [] {
    FieldList m;
    auto add
        = [&m](const char* key, Field field) { m.emplace_back(key, std::move(field)); };
    add("mode",
        named(
            [](auto& c) -> auto& { return c.mode; },
            parseMapperMode,
            [](MapperMode v) { return toString(v); }));
    add("scan.min_range", value([](auto& c) -> auto& { return c.scan.min_range; }));
    add("scan.max_range", value([](auto& c) -> auto& { return c.scan.max_range; }));
    add("scan.voxel_leaf", value([](auto& c) -> auto& { return c.scan.voxel_leaf; }));
    add("scan.deskew", value([](auto& c) -> auto& { return c.scan.deskew; }));
    add("scan.deskew_use_imu",
        value([](auto& c) -> auto& { return c.scan.deskew_use_imu; }));
    add("scan.min_scan_points",
        value([](auto& c) -> auto& { return c.scan.min_scan_points; }));
    add("map.epsilon", value([](auto& c) -> auto& { return c.map.epsilon; }));
    add("map.r_max", value([](auto& c) -> auto& { return c.map.r_max; }));
    add("map.target_leaf", value([](auto& c) -> auto& { return c.map.target_leaf; }));
    add("map.tile_size", value([](auto& c) -> auto& { return c.map.tile_size; }));
    add("map.gaussian_k", value([](auto& c) -> auto& { return c.map.gaussian_k; }));
    add("map.gaussian_radius",
        value([](auto& c) -> auto& { return c.map.gaussian_radius; }));
    add("map.gaussian_min_neighbours",
        value([](auto& c) -> auto& { return c.map.gaussian_min_neighbours; }));
    add("map_index.type",
        named(
            [](auto& c) -> auto& { return c.map_index.type; },
            parseMapIndex,
            [](MapIndex v) { return toString(v); }));
    add("map_index.rebuild_distance",
        value([](auto& c) -> auto& { return c.map_index.rebuild_distance; }));
    add("map_index.rebuild_max_scans",
        value([](auto& c) -> auto& { return c.map_index.rebuild_max_scans; }));
    add("icp.max_iterations",
        value([](auto& c) -> auto& { return c.icp.max_iterations; }));
    add("icp.max_correspondence_distance",
        value([](auto& c) -> auto& { return c.icp.max_correspondence_distance; }));
    add("icp.translation_epsilon",
        value([](auto& c) -> auto& { return c.icp.translation_epsilon; }));
    add("icp.rotation_epsilon",
        value([](auto& c) -> auto& { return c.icp.rotation_epsilon; }));
    add("icp.stop_when_objective_rises",
        value([](auto& c) -> auto& { return c.icp.stop_when_objective_rises; }));
    add("icp.reject_back_faces",
        value([](auto& c) -> auto& { return c.icp.reject_back_faces; }));
    add("icp.cost_mode",
        named(
            [](auto& c) -> auto& { return c.icp.cost_mode; },
            detail::parseCostMode,
            detail::costModeName));
    add("icp.scale", value([](auto& c) -> auto& { return c.icp.scale; }));
    add("icp.robust_kernel.type",
        named(
            [](auto& c) -> auto& { return c.icp.robust_kernel.type; },
            parseRobustKernelType,
            [](RobustKernelType v) { return toString(v); }));
    add("icp.robust_kernel.scale",
        value([](auto& c) -> auto& { return c.icp.robust_kernel.scale; }));
    add("icp.robust_kernel.adaptive_scale",
        value([](auto& c) -> auto& { return c.icp.robust_kernel.adaptive_scale; }));
    add("icp.weighting",
        named(
            [](auto& c) -> auto& { return c.icp.weighting; },
            parseWeighting,
            [](Weighting v) { return toString(v); }));
    add("icp.information.range_sigma",
        value([](auto& c) -> auto& { return c.icp.information.range_sigma; }));
    add("icp.information.correlation_length",
        value([](auto& c) -> auto& { return c.icp.information.correlation_length; }));
    add("icp.information.registration_sigma",
        value([](auto& c) -> auto& { return c.icp.information.registration_sigma; }));
    add("prior.heading_estimation_distance",
        value([](auto& c) -> auto& { return c.prior.heading_estimation_distance; }));
    add("prior.moving_speed",
        value([](auto& c) -> auto& { return c.prior.moving_speed; }));
    add("prior.heading_track_segment",
        value([](auto& c) -> auto& { return c.prior.heading_track_segment; }));
    add("prior.heading_observation_sigma",
        value([](auto& c) -> auto& { return c.prior.heading_observation_sigma; }));
    add("prior.heading_offset_walk",
        value([](auto& c) -> auto& { return c.prior.heading_offset_walk; }));
    add("prior.accel_sigma",
        value([](auto& c) -> auto& { return c.prior.accel_sigma; }));
    add("prior.accel_sigma_min",
        value([](auto& c) -> auto& { return c.prior.accel_sigma_min; }));
    add("prior.initial_velocity_sigma",
        value([](auto& c) -> auto& { return c.prior.initial_velocity_sigma; }));
    add("prior.map_drift_sigma",
        value([](auto& c) -> auto& { return c.prior.map_drift_sigma; }));
    add("prior.imu_rotation_rate_sigma",
        value([](auto& c) -> auto& { return c.prior.imu_rotation_rate_sigma; }));
    add("prior.angular_accel_sigma",
        value([](auto& c) -> auto& { return c.prior.angular_accel_sigma; }));
    add("prior.registration_sigma",
        value([](auto& c) -> auto& { return c.prior.registration_sigma; }));
    add("prior.registration_rotation_sigma",
        value([](auto& c) -> auto& { return c.prior.registration_rotation_sigma; }));
    add("prior.map_anchor_distance",
        value([](auto& c) -> auto& { return c.prior.map_anchor_distance; }));
    add("prior.output_drift",
        named(
            [](auto& c) -> auto& { return c.prior.output_drift; },
            parseOutputDrift,
            [](OutputDrift v) { return toString(v); }));
    add("gate.sigmas", value([](auto& c) -> auto& { return c.gate.sigmas; }));
    add("gate.evidence", value([](auto& c) -> auto& { return c.gate.evidence; }));
    add("penalties.attitude.gravity_arm",
        value([](auto& c) -> auto& { return c.penalties.attitude.gravity_arm; }));
    add("penalties.attitude.heading_arm",
        value([](auto& c) -> auto& { return c.penalties.attitude.heading_arm; }));
    add("penalties.attitude.roll_pitch_stddev",
        value([](auto& c) -> auto& { return c.penalties.attitude.roll_pitch_stddev; }));
    add("penalties.attitude.heading_stddev",
        value([](auto& c) -> auto& { return c.penalties.attitude.heading_stddev; }));
    add("penalties.attitude.correlated",
        value([](auto& c) -> auto& { return c.penalties.attitude.correlated; }));
    add("penalties.gnss_covariance_scale",
        value([](auto& c) -> auto& { return c.penalties.gnss_covariance_scale; }));
    add("fallback.min_correspondences",
        value([](auto& c) -> auto& { return c.fallback.min_correspondences; }));
    add("fallback.min_correspondence_ratio",
        value([](auto& c) -> auto& { return c.fallback.min_correspondence_ratio; }));
    add("fallback.max_translation",
        value([](auto& c) -> auto& { return c.fallback.max_translation; }));
    add("parallelism.threads",
        value([](auto& c) -> auto& { return c.parallelism.threads; }));
    add("parallelism.min_points_for_threads_gaussians", value([](auto& c) -> auto& {
          return c.parallelism.min_points_for_threads_gaussians;
        }));
    add("parallelism.min_points_for_threads_search", value([](auto& c) -> auto& {
          return c.parallelism.min_points_for_threads_search;
        }));
    add("parallelism.min_pairs_for_threads_accumulation", value([](auto& c) -> auto& {
          return c.parallelism.min_pairs_for_threads_accumulation;
        }));
    return m;
  }();
  return f;
}

const std::map<std::string, const Field*>&
fields()
{
  static const std::map<std::string, const Field*> f = [] {
    std::map<std::string, const Field*> m;
    for (const auto& [key, field] : fieldList())
      m[key] = &field;
    return m;
  }();
  return f;
}

/// The sections: every proper dotted prefix of a key (`map`, `icp.robust_kernel`).
const std::set<std::string>&
sections()
{
  static const std::set<std::string> s = [] {
    std::set<std::string> out;
    for (const auto& [key, field] : fieldList())
      for (auto dot = key.find('.'); dot != std::string::npos;
           dot = key.find('.', dot + 1))
        out.insert(key.substr(0, dot));
    return out;
  }();
  return s;
}

/// The entry of a key of the flat layout; null for the others.
const MovedConfigKey*
movedTo(const std::string& old_key)
{
  for (const MovedConfigKey& m : movedMapperConfigKeys())
    if (old_key == m.old_key)
      return &m;
  return nullptr;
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
    const bool section = sections().count(key) > 0;
    // A key of the flat layout; `map_index` is one as a scalar, the section as a map.
    if (prefix.empty() && !(section && kv.second.IsMap()))
      if (const MovedConfigKey* moved = movedTo(name)) {
        if (*moved->new_key == '\0')
          throw std::runtime_error(path + ": key '" + name
                                   + "' was removed: " + moved->removed_because);
        throw std::runtime_error(path + ": key '" + name + "' moved to '"
                                 + moved->new_key + "'");
      }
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
      it->second->read(config, kv.second);
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": bad value for '" + key + "': " + e.what());
    }
  }
}

/// The components of a dotted key.
std::vector<std::string>
splitKey(const std::string& key)
{
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (auto dot = key.find('.'); dot != std::string::npos; dot = key.find('.', begin)) {
    parts.push_back(key.substr(begin, dot - begin));
    begin = dot + 1;
  }
  parts.push_back(key.substr(begin));
  return parts;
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
  // The sections open above the key being written, outermost first.
  std::vector<std::string> open;
  for (const auto& [key, f] : fieldList()) {
    std::vector<std::string> parts = splitKey(key);
    const std::string leaf = parts.back();
    parts.pop_back();
    std::size_t common = 0;
    while (common < open.size() && common < parts.size()
           && open[common] == parts[common])
      ++common;
    for (std::size_t i = common; i < parts.size(); ++i)
      os << std::string(2 * i, ' ') << parts[i] << ":\n";
    open = parts;
    os << std::string(2 * parts.size(), ' ') << leaf << ": " << f.write(config) << "\n";
  }
  return os.str();
}

} // namespace mapper
} // namespace pcl_penalty_icp
