// MapperConfig: mode names, the parts' checks, the YAML loader (sections, unknown and
// moved keys named) and its writer.
#include <pcl_penalty_icp/mapper/mapper.h>
#include <pcl_penalty_icp/mapper/mapper_config.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
namespace mp = pcl_penalty_icp::mapper;
namespace io = pcl_penalty_icp::io;
namespace ppi = pcl_penalty_icp;

namespace {

/// A scratch folder for YAML files, removed at the end of the test.
class YamlFiles
{
public:
  YamlFiles()
  : dir_(fs::temp_directory_path() / ("ppi_cfg_" + std::to_string(::getpid())))
  {
    fs::create_directories(dir_);
  }
  ~YamlFiles()
  {
    fs::remove_all(dir_);
  }
  /// Writes `text` into `name` and returns its path.
  std::string
  write(const std::string& name, const std::string& text) const
  {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  /// The loader's message for `text` (empty and a test failure when it loads).
  std::string
  error(const std::string& text) const
  {
    const std::string path = write("error.yaml", text);
    try {
      mp::loadMapperConfigYaml(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return "";
  }

private:
  fs::path dir_;
};

/// Every dotted key of toYaml's text, sections included (two spaces a level).
std::set<std::string>
keysOf(const std::string& yaml)
{
  std::set<std::string> keys;
  std::vector<std::string> path;
  std::istringstream in(yaml);
  for (std::string line; std::getline(in, line);) {
    const std::size_t indent = line.find_first_not_of(' ');
    const std::string name = line.substr(indent, line.find(':') - indent);
    path.resize(indent / 2);
    std::string key;
    for (const auto& p : path)
      key += p + ".";
    keys.insert(key + name);
    path.push_back(name);
  }
  return keys;
}

TEST(MapperConfig, ModesAndYaml)
{
  EXPECT_EQ(mp::parseMapperMode("penalty-gnss"), mp::MapperMode::PenaltyGnss);
  EXPECT_EQ(mp::toString(mp::parseMapperMode("Baseline")), "baseline");
  EXPECT_THROW(mp::parseMapperMode("icp"), std::invalid_argument);
  const YamlFiles files;
  const auto c = mp::loadMapperConfigYaml(
      files.write("ok.yaml",
                  "mode: baseline\nmap:\n  epsilon: 0.1\npenalties:\n  attitude:\n"
                  "    heading_stddev: 0.02\n"
                  "icp:\n  robust_kernel: {type: cauchy, scale: 2}\n"));
  EXPECT_EQ(c.mode, mp::MapperMode::Baseline);
  EXPECT_DOUBLE_EQ(c.map.epsilon, 0.1);
  EXPECT_DOUBLE_EQ(c.penalties.attitude.heading_stddev, 0.02);
  EXPECT_EQ(c.icp.robust_kernel.type, ppi::RobustKernelType::Cauchy);
  EXPECT_DOUBLE_EQ(c.icp.robust_kernel.scale, 2.0);
  EXPECT_EQ(c.map.r_max, mp::MapConfig().r_max); // the rest stays the default
  const std::string unknown = files.error("map:\n  epsilon: 0.1\nr_maxx: 50\n");
  EXPECT_NE(unknown.find("unknown mapper config key 'r_maxx'"), std::string::npos)
      << unknown;
  // The YAML writer round-trips.
  const auto c2 = mp::loadMapperConfigYaml(files.write("round.yaml", mp::toYaml(c)));
  EXPECT_EQ(c2.mode, c.mode);
  EXPECT_DOUBLE_EQ(c2.map.epsilon, c.map.epsilon);
  mp::MapperConfig bad;
  bad.map.epsilon = -1;
  EXPECT_THROW(mp::Mapper(bad, io::Extrinsics()), std::invalid_argument);
}

TEST(MapperConfig, EachPartNamesItsDottedKey)
{
  auto message = [](const auto& part) -> std::string {
    try {
      part.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  mp::MapperConfig c;
  c.map.epsilon = 0.0;
  EXPECT_EQ(message(c.map),
            "MapperConfig: map.epsilon must be in [0.001, 1000] (got 0)");
  EXPECT_EQ(message(c), message(c.map)); // the whole config runs the part's check
  mp::GateConfig gate;
  gate.evidence = 0;
  EXPECT_EQ(message(gate),
            "MapperConfig: gate.evidence must be in [1, 1000000] (got 0)");
  mp::PenaltiesConfig penalties;
  penalties.attitude.gravity_arm = -1.0;
  EXPECT_EQ(message(penalties),
            "MapperConfig: penalties.attitude.gravity_arm must be finite and > 0 (got "
            "-1)");
  mp::ScanConfig scan;
  scan.min_range = 200.0;
  EXPECT_NE(message(scan).find("scan.min_range must be"), std::string::npos);
  mp::IcpConfig icp;
  icp.robust_kernel.scale = 0.0;
  EXPECT_NE(message(icp).find("icp.robust_kernel.scale must be"), std::string::npos);
  mp::PriorConfig prior;
  prior.registration_sigma = 0.0;
  EXPECT_NE(message(prior).find("prior.registration_sigma must be"), std::string::npos);
  prior = mp::PriorConfig();
  prior.accel_sigma_min = 3.0; // above the bound accel_sigma (2)
  EXPECT_EQ(message(prior),
            "MapperConfig: prior.accel_sigma_min must be in [0.001, 2] (got 3)");
  icp = mp::IcpConfig();
  icp.information.range_sigma = -1.0;
  EXPECT_NE(message(icp).find("icp.information: "), std::string::npos);
  mp::FallbackConfig fallback;
  fallback.max_translation = 0.0;
  EXPECT_NE(message(fallback).find("fallback.max_translation must be"),
            std::string::npos);
  mp::MapIndexConfig index;
  index.rebuild_max_scans = 0;
  EXPECT_NE(message(index).find("map_index.rebuild_max_scans must be"),
            std::string::npos);
  EXPECT_EQ(message(mp::MapperConfig()), "accepted");
}

TEST(MapperConfig, EveryFlatKeyNamesItsNewKey)
{
  const YamlFiles files;
  const std::string path = files.write("error.yaml", "");
  // Written out, so that an empty or wrong table cannot pass.
  EXPECT_EQ(files.error("epsilon: 0.05\n"),
            path + ": key 'epsilon' moved to 'map.epsilon'");
  EXPECT_EQ(files.error("icp_max_iterations: 30\n"),
            path + ": key 'icp_max_iterations' moved to 'icp.max_iterations'");
  EXPECT_EQ(files.error("prior_accel_sigma: 2\n"),
            path + ": key 'prior_accel_sigma' moved to 'prior.accel_sigma'");
  EXPECT_EQ(files.error("gnss_gate_max_rejections: 3\n"),
            path + ": key 'gnss_gate_max_rejections' moved to 'gate.evidence'");
  // Keys of the former prior that have no successor say why.
  EXPECT_EQ(files.error("prior_gnss_max_sigma: 0.5\n"),
            path
                + ": key 'prior_gnss_max_sigma' was removed: every fix is used through "
                  "its covariance; outliers are the gate's (gate.sigmas)");
  EXPECT_NE(files.error("fallback_max_rotation_deg: 10\n").find("was removed: "),
            std::string::npos);
  EXPECT_EQ(files.error("gnss_gate_sigmas: 5\n"),
            path + ": key 'gnss_gate_sigmas' moved to 'gate.sigmas'");
  EXPECT_EQ(
      files.error("fallback_max_translation: 3\n"),
      path + ": key 'fallback_max_translation' moved to 'fallback.max_translation'");
  EXPECT_EQ(files.error("map_index: incremental\n"),
            path + ": key 'map_index' moved to 'map_index.type'");
  EXPECT_EQ(files.error("attitude:\n  gravity_arm: 2\n"),
            path + ": key 'attitude' moved to 'penalties.attitude'");
  EXPECT_EQ(files.error("robust_kernel: {type: huber}\n"),
            path + ": key 'robust_kernel' moved to 'icp.robust_kernel'");
  // Every member of the flat MapperConfig but mode and parallelism.
  const auto& moved = mp::movedMapperConfigKeys();
  ASSERT_EQ(moved.size(), 40u);
  const std::set<std::string> keys = keysOf(mp::toYaml(mp::MapperConfig()));
  std::set<std::string> olds;
  for (const mp::MovedConfigKey& m : moved) {
    EXPECT_TRUE(olds.insert(m.old_key).second) << m.old_key << " listed twice";
    const std::string error
        = files.error(std::string("mode: penalty\n") + m.old_key + ": 1\n");
    if (*m.new_key == '\0') { // removed: the reason is given
      EXPECT_NE(std::string(m.removed_because), "") << m.old_key;
      EXPECT_EQ(error,
                path + ": key '" + m.old_key + "' was removed: " + m.removed_because);
      continue;
    }
    EXPECT_EQ(keys.count(m.new_key), 1u) << m.new_key << " is not a key";
    // A value of any type: the key is refused before its value is read.
    EXPECT_EQ(error, path + ": key '" + m.old_key + "' moved to '" + m.new_key + "'");
  }
  // The sections are read as they are, only the former scalar map_index moved.
  EXPECT_EQ(mp::loadMapperConfigYaml(files.write("index.yaml",
                                                 "map_index:\n  type: "
                                                 "rebuild\n"))
                .map_index.type,
            mp::MapIndex::Rebuild); // not the default
}

TEST(MapperConfig, UnknownKeysInsideSectionsAreNamedWithTheirSection)
{
  const YamlFiles files;
  auto names = [&](const std::string& text, const std::string& what) {
    const std::string e = files.error(text);
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  names("map:\n  epsilonn: 0.1\n", "unknown mapper config key 'map.epsilonn'");
  names("icp:\n  icp_max_iterations: 3\n",
        "unknown mapper config key 'icp.icp_max_iterations'");
  names("penalties:\n  attitude:\n    gravity: 1\n",
        "unknown mapper config key 'penalties.attitude.gravity'");
  names("gate: {gnss_gate_sigmas: 5}\n",
        "unknown mapper config key 'gate.gnss_gate_sigmas'");
  names("map.epsilon: 0.1\n", "unknown mapper config key 'map.epsilon'");
  names("maps:\n  epsilon: 0.1\n", "unknown mapper config key 'maps'");
  names("map:\n  epsilon: 0.1\n  epsilon: 0.2\n",
        "mapper config key 'map.epsilon' is given twice");
  names("map: {epsilon: 0.1}\nmap: {r_max: 50}\n",
        "mapper config key 'map' is given twice");
  names("map:\n  epsilon: five\n", "bad value for 'map.epsilon'");
  names("icp:\n  max_iterations: [1, 2]\n", "bad value for 'icp.max_iterations'");
  names("map:\n  epsilon: 0\n", "MapperConfig: map.epsilon must be in [0.001, 1000]");
}

TEST(MapperConfig, SectionsMustBeMappings)
{
  const YamlFiles files;
  // map_index is also a former flat key: as a scalar it is refused as moved (above).
  for (const std::string section :
       {"scan", "map", "icp", "prior", "gate", "penalties", "fallback", "parallelism"})
    for (const std::string value : {" 1", " [1, 2]", ""}) {
      const std::string e = files.error(section + ":" + value + "\n");
      EXPECT_NE(e.find("mapper config key '" + section + "' must be a mapping"),
                std::string::npos)
          << section << ":" << value << " -> " << e;
    }
  EXPECT_NE(files.error("map_index: [1, 2]\n").find("moved to 'map_index.type'"),
            std::string::npos);
  const std::string kernel = files.error("icp:\n  robust_kernel: huber\n");
  EXPECT_NE(kernel.find("mapper config key 'icp.robust_kernel' must be a mapping"),
            std::string::npos)
      << kernel;
  const std::string attitude = files.error("penalties:\n  attitude: 2.0\n");
  EXPECT_NE(attitude.find("mapper config key 'penalties.attitude' must be a mapping"),
            std::string::npos)
      << attitude;
}

TEST(MapperConfig, NestedRoundTripKeepsEveryField)
{
  mp::MapperConfig c;
  c.mode = mp::MapperMode::PenaltyGnss;
  c.scan = {2.25, 80.5, 0.4, false, false, 77};
  c.map.epsilon = 0.0712345678901234;
  c.map.r_max = 0.0;
  c.map.target_leaf = 0.35;
  c.map.tile_size = 12.5;
  c.map.gaussian_k = 17;
  c.map.gaussian_radius = 1.25;
  c.map.gaussian_min_neighbours = 5;
  c.map_index = {mp::MapIndex::Rebuild, 2.5, 7}; // not the default
  c.icp.max_iterations = 33;
  c.icp.max_correspondence_distance = 0.8;
  c.icp.translation_epsilon = 2e-4;
  c.icp.rotation_epsilon = 3e-4;
  c.icp.stop_when_objective_rises = true;
  c.icp.reject_back_faces = false; // not the default
  c.icp.cost_mode = ppi::CostMode::PointToGaussian;
  c.icp.scale = 123.456;
  c.icp.robust_kernel = {ppi::RobustKernelType::Cauchy, 1.0 / 3.0};
  c.icp.weighting = ppi::Weighting::Paper;
  c.icp.information.range_sigma = 0.03;
  c.icp.information.correlation_length = 2.5;
  c.icp.information.registration_sigma = 0.02;
  c.prior = {
      21.0, 0.75, 2.5, 0.03, 0.001, 1.5, 0.3, 4.0, 0.07, 0.03, 0.8, 0.06, 0.004, -1.0};
  c.gate = {4.5, 5};
  c.penalties.attitude = {9.0, 11.0, 0.004, 0.06, false};
  c.penalties.gnss_covariance_scale = 2.5;
  c.fallback = {150, 0.3, 2.5};
  c.parallelism.threads = 3;
  c.parallelism.min_points_for_threads_search = 999;
  ASSERT_NO_THROW(c.validate());
  const std::string yaml = mp::toYaml(c);
  for (const char* section : {"\nscan:\n  min_range: ",
                              "\nmap:\n  epsilon: ",
                              "\nmap_index:\n  type: rebuild\n",
                              "\nicp:\n",
                              "\n  robust_kernel:\n    type: cauchy\n",
                              "\nprior:\n",
                              "\ngate:\n",
                              "\npenalties:\n  attitude:\n",
                              "\nfallback:\n",
                              "\nparallelism:\n"})
    EXPECT_NE(yaml.find(section), std::string::npos) << section << " in\n" << yaml;
  const YamlFiles files;
  const mp::MapperConfig r = mp::loadMapperConfigYaml(files.write("round.yaml", yaml));
  EXPECT_EQ(mp::toYaml(r), yaml); // every key written, so every field equal
  EXPECT_EQ(r.mode, c.mode);
  EXPECT_EQ(r.scan.min_scan_points, 77u);
  EXPECT_FALSE(r.scan.deskew_use_imu);
  EXPECT_EQ(r.map.epsilon, c.map.epsilon); // bit for bit
  EXPECT_EQ(r.map.r_max, 0.0);
  EXPECT_EQ(r.map_index.type, mp::MapIndex::Rebuild);
  EXPECT_EQ(r.map_index.rebuild_max_scans, 7);
  EXPECT_TRUE(r.icp.stop_when_objective_rises);
  EXPECT_FALSE(r.icp.reject_back_faces);
  EXPECT_EQ(r.icp.cost_mode, ppi::CostMode::PointToGaussian);
  EXPECT_EQ(r.icp.robust_kernel.scale, 1.0 / 3.0);
  EXPECT_EQ(r.prior.map_anchor_distance, -1.0);
  EXPECT_EQ(r.gate.evidence, 5);
  EXPECT_EQ(r.icp.weighting, ppi::Weighting::Paper);
  EXPECT_EQ(r.icp.information.registration_sigma, 0.02);
  EXPECT_EQ(r.prior.registration_rotation_sigma, 0.004);
  EXPECT_FALSE(r.penalties.attitude.correlated);
  EXPECT_EQ(r.penalties.gnss_covariance_scale, 2.5);
  EXPECT_EQ(r.fallback.min_correspondences, 150u);
  EXPECT_EQ(r.parallelism.threads, 3);
  EXPECT_EQ(r.parallelism.min_points_for_threads_search, 999u);
  // The defaults round-trip too.
  EXPECT_EQ(mp::toYaml(mp::loadMapperConfigYaml(files.write("d.yaml", mp::toYaml({})))),
            mp::toYaml(mp::MapperConfig()));
}

// The configuration the README offers for forests of thin trunks loads, passes the
// checks and changes only the registration points' spacing.
TEST(MapperConfig, ShippedThinTrunksConfigChangesOnlyTheSpacing)
{
  const std::string path
      = std::string(PPI_SOURCE_DIR) + "/examples/config/thin_trunks.yaml";
  ASSERT_TRUE(fs::exists(path)) << path;
  mp::MapperConfig c = mp::loadMapperConfigYaml(path);
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.map.target_leaf, 0.15);
  c.map.target_leaf = mp::MapperConfig().map.target_leaf;
  EXPECT_EQ(mp::toYaml(c), mp::toYaml(mp::MapperConfig()));
}

} // namespace
