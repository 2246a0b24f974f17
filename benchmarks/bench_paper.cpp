// bench_paper: the table the paper lacks (Babin et al., FSR 2019, section 4 compares
// prior / baseline / penalty maps by pictures only). Simulates the presets, maps each
// in the four mapper configurations and judges the outputs with the eval library:
// ATE (unaligned and SE(3)-aligned), RPE per 10 m and 100 m, loop-closure gap, pitch
// error RMS (whole run and the open straight leg), crispness (mean map entropy, mean
// plane thickness), distance of map points to the true surface, time per scan, map
// points, bytes per point and fallbacks. Prints the table and writes CSV + Markdown.
//
//   bench_paper [--presets lake,forest,skidoo] [--modes
//   prior,baseline,penalty-gnss,penalty]
//               [--every 5] [--max-scans 0] [--out bench_paper_out] [--data DIR]
//               [--no-rmax] [--samples 20000] [--seed 0]
//               [--motion-distortion on|off] [--deskew on|off]
//               [--map-index incremental|rebuild] [--config YAML]
//
// The simulated scans are motion-distorted (the simulator's default) unless
// --motion-distortion off; the mapper deskews them unless --deskew off. --config
// gives the base MapperConfig of every run; --deskew and --map-index, when given,
// override its values. skidoo maps at epsilon 0.10 m (the paper's, for memory) unless
// --config sets map.epsilon. Crispness is measured on the map and on the scans stacked
// at the run's final poses, trajectory.tum, as the ATE (one point in 4 of every mapped
// scan, as the mapper used it: the same points for every run; until 041d1cb each scan
// was stacked at its pose when mapped, before the map anchor's later moves).
//
// Outputs under --out: bench_paper.csv, bench_paper.md, <preset>/groundtruth.tum and,
// per run, <preset>/<mode>/{trajectory.tum,scans.csv,summary.txt,map.pcd,errors.csv}
// (errors.csv: stamp, distance, position error, pitch and roll error per pose).
// --no-rmax adds a `penalty-nocut` run (r_max = 0, the whole map as target) for the
// timing comparison of the paper's cut map.
#include "bench_format.h"
#include <pcl_penalty_icp/app/malloc_policy.h>
#include <pcl_penalty_icp/app/omp_wait_policy.h>
#include <pcl_penalty_icp/app/sigint_stop.h>
#include <pcl_penalty_icp/eval/map_metrics.h>
#include <pcl_penalty_icp/eval/trajectory_metrics.h>
#include <pcl_penalty_icp/io/atomic_file.h>
#include <pcl_penalty_icp/io/csv_table.h>
#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/io/trajectory_io.h>
#include <pcl_penalty_icp/mapper/mapper_config.h>
#include <pcl_penalty_icp/mapper/run_mapper.h>
#include <pcl_penalty_icp/mapper/scan_stack.h>
#include <pcl_penalty_icp/sim/simulate_dataset.h>
#include <pcl_penalty_icp/sim/simulation.h>
#include <pcl_penalty_icp/sim/world.h>

#include <pcl/console/print.h>

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace ppi = pcl_penalty_icp;

namespace {

struct Options
{
  std::vector<std::string> presets{"lake", "forest", "skidoo"};
  std::vector<std::string> modes{"prior", "baseline", "penalty-gnss", "penalty"};
  int every = 5;
  std::size_t max_scans = 0;
  std::string out = "bench_paper_out";
  std::string data; // datasets (default: <out>/datasets)
  bool no_rmax = false;
  std::size_t samples = 20000;
  std::uint64_t seed = 0; // 0: the preset's
  bool distortion = true;
  /// --deskew and --map-index: when given they override --config's values, otherwise
  /// the config's (or the defaults) are used.
  std::optional<bool> deskew;
  std::optional<ppi::mapper::MapIndex> map_index;
  /// YAML of MapperConfig keys: the base of every run (the mode is then set per run,
  /// and skidoo's epsilon unless the file sets map.epsilon), to compare configurations
  /// on one dataset.
  std::string config;
};

bool
onOff(const std::string& flag, const std::string& v)
{
  if (v == "on")
    return true;
  if (v == "off")
    return false;
  throw std::invalid_argument(flag + " takes on or off (got '" + v + "')");
}

std::vector<std::string>
splitList(const std::string& s)
{
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty())
      out.push_back(item);
  return out;
}

struct Row
{
  std::string preset, mode;
  std::size_t scans = 0, fallbacks = 0, map_points = 0;
  double route_m = 0;
  double ate = 0, ate_max = 0, ate_rot = 0, ate_aligned = 0;
  double rpe10 = 0, rpe100 = 0, rpe10_deg = 0;
  double loop_gap = 0, loop_gap_z = 0;
  double pitch_rms = 0, pitch_rms_open = 0, roll_rms = 0;
  double entropy = 0, thickness = 0, stacked_thickness = 0;
  double surf_mean = 0, surf_p95 = 0;
  double time_median_ms = 0, time_mean_ms = 0, bytes_per_point = 0;
};

double
noteNumber(const std::map<std::string, std::string>& notes, const std::string& key)
{
  const auto it = notes.find(key);
  return it == notes.end() ? -1.0 : std::atof(it->second.c_str());
}

/// Poses of `traj` with stamps in [t0, t1].
std::vector<ppi::io::StampedPose>
between(const std::vector<ppi::io::StampedPose>& traj, double t0, double t1)
{
  std::vector<ppi::io::StampedPose> out;
  for (const auto& p : traj)
    if (p.stamp >= t0 && p.stamp <= t1)
      out.push_back(p);
  return out;
}

/// Judges one mapper run (only its files and the ground truth).
void
evaluate(const std::string& run_dir,
         const std::vector<ppi::io::StampedPose>& gt,
         const std::map<std::string, std::string>& notes,
         const ppi::sim::World& world,
         std::size_t samples,
         Row& row)
{
  const auto est = ppi::io::readTum(run_dir + "/trajectory.tum");
  const auto ate = ppi::eval::absoluteTrajectoryError(est, gt, false);
  row.ate = ate.rmse_position;
  row.ate_max = ate.max_position;
  row.ate_rot = ate.rmse_rotation_deg;
  row.ate_aligned = ppi::eval::absoluteTrajectoryError(est, gt, true).rmse_position;
  const auto r10 = ppi::eval::relativePoseError(est, gt, 10.0);
  row.rpe10 = r10.rmse_translation;
  row.rpe10_deg = r10.rmse_rotation_deg;
  row.rpe100 = ppi::eval::relativePoseError(est, gt, 100.0).rmse_translation;
  row.loop_gap = ppi::eval::loopClosureGap(est, gt);
  row.loop_gap_z = ppi::eval::loopClosureGapVector(est, gt).z();
  const auto pitch = ppi::eval::pitchErrorSeries(est, gt);
  const auto roll = ppi::eval::rollErrorSeries(est, gt);
  row.pitch_rms = ppi::eval::seriesRms(pitch);
  row.roll_rms = ppi::eval::seriesRms(roll);
  const double t0 = noteNumber(notes, "open_straight_start_stamp");
  const double t1 = noteNumber(notes, "open_straight_end_stamp");
  row.pitch_rms_open = t1 > t0 ? ppi::eval::seriesRms(
                           ppi::eval::pitchErrorSeries(between(est, t0, t1), gt))
                               : std::nan("");

  // Per-pose errors for the plots.
  ppi::io::CsvTable e({"stamp",
                       "distance",
                       "position_error",
                       "pitch_error_deg",
                       "roll_error_deg",
                       "z",
                       "gt_z"},
                      16);
  const auto pairs = ppi::eval::associateByStamp(est, gt);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto& [ie, ig] = pairs[k];
    e.row() << est[ie].stamp << pitch[k].first
            << (est[ie].pose.translation() - gt[ig].pose.translation()).norm()
            << pitch[k].second << roll[k].second << est[ie].pose.translation().z()
            << gt[ig].pose.translation().z();
  }
  e.save(run_dir + "/errors.csv");

  const std::string map_path = run_dir + "/map.pcd";
  if (fs::exists(map_path)) {
    const auto map = ppi::eval::loadMapCloud(map_path);
    row.map_points = map->size();
    row.entropy = ppi::eval::meanMapEntropy(*map, 0.3, samples);
    row.thickness = ppi::eval::meanPlaneThickness(*map, 0.3, samples);
    const auto sd = ppi::eval::surfaceDistance(
        *map,
        [&](const Eigen::Vector3d& p) { return world.distanceToSurface(p); },
        samples);
    row.surf_mean = sd.mean;
    row.surf_p95 = sd.p95;
  }
}

} // namespace

using ppi_bench::fmt;

int
main(int argc, char** argv)
{
  pcl_penalty_icp::app::passiveOmpWaitByDefault(argv); // before any thread
  pcl_penalty_icp::app::keepFreedMemoryByDefault();
  Options opt;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const auto value = [&]() -> std::string {
        if (i + 1 >= argc)
          throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--presets")
        opt.presets = splitList(value());
      else if (a == "--modes")
        opt.modes = splitList(value());
      else if (a == "--every")
        opt.every = std::max(1, std::atoi(value().c_str()));
      else if (a == "--max-scans")
        opt.max_scans = std::strtoull(value().c_str(), nullptr, 10);
      else if (a == "--out")
        opt.out = value();
      else if (a == "--data")
        opt.data = value();
      else if (a == "--samples")
        opt.samples = std::strtoull(value().c_str(), nullptr, 10);
      else if (a == "--seed")
        opt.seed = std::strtoull(value().c_str(), nullptr, 10);
      else if (a == "--no-rmax")
        opt.no_rmax = true;
      else if (a == "--motion-distortion")
        opt.distortion = onOff(a, value());
      else if (a == "--deskew")
        opt.deskew = onOff(a, value());
      else if (a == "--map-index")
        opt.map_index = ppi::mapper::parseMapIndex(value());
      else if (a == "--config")
        opt.config = value();
      else {
        std::fprintf(stderr,
                     "usage: %s [--presets lake,forest,skidoo] [--modes "
                     "prior,baseline,penalty-gnss,penalty] [--every N] [--max-scans N] "
                     "[--out DIR] [--data DIR] [--no-rmax] [--samples N] [--seed S] "
                     "[--motion-distortion on|off] [--deskew on|off] "
                     "[--map-index incremental|rebuild] [--config YAML]\n",
                     argv[0]);
        return 1;
      }
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bench_paper: %s\n", e.what());
    return 1;
  }
  ppi::mapper::MapperConfig base;
  bool config_sets_epsilon = false; // else skidoo maps at the paper's 0.10 m
  if (!opt.config.empty()) {
    try {
      base = ppi::mapper::loadMapperConfigYaml(opt.config);
      const YAML::Node map = YAML::LoadFile(opt.config)["map"];
      config_sets_epsilon = map.IsMap() && map["epsilon"].IsDefined();
    } catch (const std::exception& e) {
      std::fprintf(
          stderr, "bench_paper: --config %s: %s\n", opt.config.c_str(), e.what());
      return 1;
    }
  }
  if (opt.deskew)
    base.scan.deskew = *opt.deskew;
  if (opt.map_index)
    base.map_index.type = *opt.map_index;
  if (opt.data.empty())
    opt.data = opt.out + "/datasets";
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  fs::create_directories(opt.out);
  std::vector<Row> rows;

  try {
    for (const auto& preset : opt.presets) {
      auto sim_config = ppi::sim::presetConfig(preset);
      sim_config.every_n = opt.every;
      sim_config.motion_distortion = opt.distortion;
      if (opt.seed != 0)
        sim_config.seed = opt.seed;
      // --max-scans also stops the simulation: the scans after it are never mapped.
      sim_config.max_scans = opt.max_scans;
      const std::string ds_dir
          = opt.data + "/" + preset + "_every" + std::to_string(opt.every) + "_seed"
            + std::to_string(sim_config.seed)
            + (opt.distortion ? "_distorted" : "_undistorted")
            + (opt.max_scans > 0 ? "_first" + std::to_string(opt.max_scans) : "");
      if (!ppi::io::NativeDataset::looksLike(ds_dir)) {
        std::printf("[%s] simulating (every %d) into %s\n",
                    preset.c_str(),
                    opt.every,
                    ds_dir.c_str());
        std::fflush(stdout);
        ppi::sim::simulateDataset(sim_config, ds_dir);
      }
      const auto dataset = ppi::io::NativeDataset::open(ds_dir);
      const auto& gt = dataset->groundTruth();
      if (gt.empty())
        throw std::runtime_error(ds_dir + " has no ground truth");
      const std::string preset_dir = opt.out + "/" + preset;
      fs::create_directories(preset_dir);
      ppi::io::writeTum(preset_dir + "/groundtruth.tum", gt);
      const ppi::sim::Simulation simulation(
          sim_config); // the true world, for eval only
      const double route_m = ppi::eval::travelledDistance(gt).back();

      std::vector<std::pair<std::string, ppi::mapper::MapperConfig>> runs;
      for (const auto& m : opt.modes) {
        ppi::mapper::MapperConfig c = base;
        c.mode = ppi::mapper::parseMapperMode(m);
        if (preset == "skidoo" && !config_sets_epsilon)
          c.map.epsilon = 0.10; // the paper's value for the 2 km loop (memory)
        runs.emplace_back(ppi::mapper::toString(c.mode), c);
      }
      if (opt.no_rmax) {
        ppi::mapper::MapperConfig c = base;
        c.map.r_max = 0.0;
        if (preset == "skidoo" && !config_sets_epsilon)
          c.map.epsilon = 0.10;
        runs.emplace_back("penalty-nocut", c);
      }
      for (const auto& [name, config] : runs) {
        const std::string run_dir = preset_dir + "/" + name;
        std::printf("[%s] mapping %s (%zu scans)\n",
                    preset.c_str(),
                    name.c_str(),
                    dataset->info().num_scans);
        std::fflush(stdout);
        ppi::mapper::RunOptions ro;
        ro.max_scans = opt.max_scans;
        // Ctrl-C ends this run early (its outputs still written), then the next starts.
        const ppi::app::SigintStop sigint;
        ro.stop = &sigint.flag();
        ppi::mapper::ScanStack stack(4);
        ro.on_scan = [&stack](const ppi::mapper::Mapper& m) { stack.add(m); };
        const auto summary = ppi::mapper::runMapper(*dataset, config, run_dir, ro);
        Row row;
        row.preset = preset;
        row.mode = name;
        row.route_m = route_m;
        row.scans = summary.scans_processed;
        row.fallbacks = summary.fallbacks;
        row.time_median_ms = summary.median_time_per_scan_ms;
        row.time_mean_ms = summary.mean_time_per_scan_ms;
        row.bytes_per_point = summary.bytes_per_point;
        evaluate(run_dir, gt, dataset->sensor(), simulation.world(), opt.samples, row);
        row.map_points = summary.map_points;
        // At the poses written at the end (trajectory.tum), which the ATE judges too.
        row.stacked_thickness = ppi::eval::meanPlaneThickness(
            stack.cloud(ppi::io::readTum(run_dir + "/trajectory.tum")),
            0.3,
            opt.samples);
        rows.push_back(row);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_paper: %s\n", e.what());
    return 1;
  }

  ppi::io::CsvTable csv({"preset",
                         "mode",
                         "route_m",
                         "scans",
                         "ate_m",
                         "ate_max_m",
                         "ate_rot_deg",
                         "ate_aligned_m",
                         "rpe10_m",
                         "rpe10_deg",
                         "rpe100_m",
                         "loop_gap_m",
                         "loop_gap_z_m",
                         "pitch_rms_deg",
                         "pitch_rms_open_deg",
                         "roll_rms_deg",
                         "entropy",
                         "thickness_m",
                         "stacked_thickness_m",
                         "surface_mean_m",
                         "surface_p95_m",
                         "time_median_ms",
                         "time_mean_ms",
                         "map_points",
                         "bytes_per_point",
                         "fallbacks"});
  std::ostringstream md;
  md << "# bench_paper\n\nSimulated presets (every " << opt.every
     << " scans, motion distortion " << (opt.distortion ? "on" : "off") << ", deskew "
     << (base.scan.deskew ? "on" : "off") << ", map index "
     << ppi::mapper::toString(base.map_index.type)
     << "), the four mapper configurations. ATE/RPE/loop gap in m against the "
        "simulator's ground truth; crispness on the map and on the scans stacked at "
        "the run's final poses, trajectory.tum (stacked: one point in 4 of every scan, "
        "the same points for every run) (radius 0.3 m, lower is crisper); "
        "surface: distance of map points to the true world surface.\n\n"
     << "| preset | mode | ATE m | ATE aligned m | RPE/10 m | RPE/100 m | loop gap m | "
        "pitch RMS deg | pitch RMS open deg | entropy | thickness cm | stacked cm | "
        "surface mean cm "
        "| "
        "ms/scan | map points | B/point | fallbacks |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::printf(
      "\n%-7s %-14s %7s %7s %7s %7s %7s %7s %7s %8s %7s %7s %7s %7s %9s %6s %5s\n",
      "preset",
      "mode",
      "ATE",
      "ATEal",
      "RPE10",
      "RPE100",
      "gap",
      "pitch",
      "p.open",
      "entropy",
      "thick",
      "stack",
      "surf",
      "ms",
      "points",
      "B/pt",
      "fb");
  for (const auto& r : rows) {
    csv.row() << r.preset << r.mode << r.route_m << r.scans << r.ate << r.ate_max
              << r.ate_rot << r.ate_aligned << r.rpe10 << r.rpe10_deg << r.rpe100
              << r.loop_gap << r.loop_gap_z << r.pitch_rms << r.pitch_rms_open
              << r.roll_rms << r.entropy << r.thickness << r.stacked_thickness
              << r.surf_mean << r.surf_p95 << r.time_median_ms << r.time_mean_ms
              << r.map_points << r.bytes_per_point << r.fallbacks;
    md << "| " << r.preset << " | " << r.mode << " | " << fmt(r.ate) << " | "
       << fmt(r.ate_aligned) << " | " << fmt(r.rpe10) << " | " << fmt(r.rpe100) << " | "
       << fmt(r.loop_gap) << " | " << fmt(r.pitch_rms, 2) << " | "
       << fmt(r.pitch_rms_open, 2) << " | " << fmt(r.entropy, 2) << " | "
       << fmt(100 * r.thickness, 2) << " | " << fmt(100 * r.stacked_thickness, 2)
       << " | " << fmt(100 * r.surf_mean, 2) << " | " << fmt(r.time_median_ms, 1)
       << " | " << r.map_points << " | " << fmt(r.bytes_per_point, 1) << " | "
       << r.fallbacks << " |\n";
    std::printf(
        "%-7s %-14s %7.3f %7.3f %7.3f %7.3f %7.3f %7.2f %7.2f %8.3f %7.4f %7.4f %7.4f "
        "%7.1f %9zu %6.1f %5zu\n",
        r.preset.c_str(),
        r.mode.c_str(),
        r.ate,
        r.ate_aligned,
        r.rpe10,
        r.rpe100,
        r.loop_gap,
        r.pitch_rms,
        r.pitch_rms_open,
        r.entropy,
        r.thickness,
        r.stacked_thickness,
        r.surf_mean,
        r.time_median_ms,
        r.map_points,
        r.bytes_per_point,
        r.fallbacks);
  }
  csv.save(opt.out + "/bench_paper.csv");
  ppi::io::writeTextAtomically(opt.out + "/bench_paper.md", md.str());
  std::printf("wrote %s/bench_paper.csv and bench_paper.md\n", opt.out.c_str());
  return 0;
}
