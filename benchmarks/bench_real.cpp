// bench_real: the mapper on the shared real sequences. nuScenes keyframes (39 scans,
// HDL-32E, ~91 m) with GNSS/IMU streams generated from their ground truth for each
// receiver grade (sim/streams_dataset.h, written to a temporary folder), mapped in
// each mode; KITTI-360 (30 scans, HDL-64E, no ground truth, no GNSS) mapped by the
// baseline, crispness only. Trajectory figures from the eval library (ATE unaligned
// and SE(3)-aligned, RPE per 10 m, end-to-end gap); crispness = plane sigma and mean
// map entropy (0.3 m) of the raw scans stacked at each run's poses, the same points
// for every run; cost = ms per scan (median, p99) and map points; how the steps climb
// in the scan frame (eval::stepElevationDeg: mean and sd, ground truth included).
//
//   bench_real [--data ../shared/data] [--out bench_real_out] [--grades
//   rtk,float,single]
//              [--modes prior,baseline,penalty-gnss,penalty] [--max-scans 0] [--seed 1]
//
// Outputs (one set, replaced as a whole: mapper::OutputFolder): bench_real.csv,
// bench_real.md, real_<sequence>/groundtruth.tum and per run
// real_<sequence>/<grade>_<mode>/{trajectory.tum,scans.csv,summary.txt,errors.csv}.
#include "bench_format.h"
#include "stacked_scans.h"

#include <pcl_penalty_icp/app/malloc_policy.h>
#include <pcl_penalty_icp/app/omp_wait_policy.h>
#include <pcl_penalty_icp/eval/trajectory_metrics.h>
#include <pcl_penalty_icp/io/atomic_file.h>
#include <pcl_penalty_icp/io/csv_table.h>
#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/io/open_dataset.h>
#include <pcl_penalty_icp/io/trajectory_plane.h>
#include <pcl_penalty_icp/mapper/output_folder.h>
#include <pcl_penalty_icp/mapper/run_mapper.h>
#include <pcl_penalty_icp/sim/streams_dataset.h>

#include <pcl/console/print.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
namespace ppi = pcl_penalty_icp;

namespace {

// Crispness points: every 4th raw point between 2.5 m (inside: the car's own roof and
// body) and 60 m (beyond: too sparse for a 0.3 m neighbourhood).
constexpr int kStride = 4;
constexpr double kMinRange = 2.5;
constexpr double kMaxRange = 60.0;
// A ground truth whose positions lie within this RMS (m) of one plane is a 2D
// localization's (x, y, yaw; z set to 0), not a measured 3D track.
constexpr double kFlatWorldRms = 0.02;

struct Row
{
  std::string sequence, grade, mode;
  std::size_t scans = 0, map_points = 0, fallbacks = 0;
  double ate = NAN, ate_aligned = NAN, rpe10 = NAN, gap = NAN;
  /// ATE split along the ground truth's plane normal (its height) and across it.
  double ate_vertical = NAN, ate_horizontal = NAN;
  double plane_sigma = NAN, entropy = NAN, ms_median = NAN, ms_p99 = NAN;
  /// Elevation of the steps in the scan frame (eval::stepElevationDeg): mean, sd.
  double elevation_deg = NAN, elevation_sd_deg = NAN;
};

/// Row's step elevation figures of `trajectory`.
void
judgeSteps(const std::vector<ppi::io::StampedPose>& trajectory, Row& row)
{
  const std::vector<double> e = ppi::eval::stepElevationDeg(trajectory);
  if (e.empty())
    return;
  double mean = 0.0, sq = 0.0;
  for (double x : e)
    mean += x / static_cast<double>(e.size());
  for (double x : e)
    sq += (x - mean) * (x - mean);
  row.elevation_deg = mean;
  row.elevation_sd_deg = std::sqrt(sq / static_cast<double>(e.size()));
}

/// Trajectory figures of `est` against `gt` (`up`: the normal of gt's plane, for the
/// ATE's split), and errors.csv for the plots.
void
judgeTrajectory(const std::vector<ppi::io::StampedPose>& est,
                const std::vector<ppi::io::StampedPose>& gt,
                const Eigen::Vector3d& up,
                const std::string& run_dir,
                Row& row)
{
  row.ate = ppi::eval::absoluteTrajectoryError(est, gt, false).rmse_position;
  row.ate_aligned = ppi::eval::absoluteTrajectoryError(est, gt, true).rmse_position;
  const auto split = ppi::eval::absoluteTrajectoryErrorSplit(est, gt, up);
  row.ate_vertical = split.rmse_along;
  row.ate_horizontal = split.rmse_across;
  row.rpe10 = ppi::eval::relativePoseError(est, gt, 10.0).rmse_translation;
  row.gap = ppi::eval::loopClosureGap(est, gt);
  const auto dist = ppi::eval::travelledDistance(gt);
  // The error split as the ATE's: along `up` (the height a 2D ground truth does not
  // measure) and across it.
  const Eigen::Vector3d u = up.normalized();
  ppi::io::CsvTable e(
      {"stamp", "distance", "position_error", "horizontal_error", "vertical_error"},
      12);
  for (const auto& [ie, ig] : ppi::eval::associateByStamp(est, gt)) {
    const Eigen::Vector3d d = est[ie].pose.translation() - gt[ig].pose.translation();
    const double along = d.dot(u);
    e.row() << est[ie].stamp << dist[ig] << d.norm() << (d - along * u).norm()
            << std::abs(along);
  }
  e.save(run_dir + "/errors.csv");
}

/// Maps `dataset` in `mode` into run_dir and judges it (against `gt`, whose plane has
/// the normal `up`, when given).
Row
mapAndJudge(const ppi::io::Dataset& dataset,
            const std::vector<ppi::io::StampedPose>& gt,
            const Eigen::Vector3d& up,
            const bench_real::StackedScans& stacked,
            const std::string& mode,
            const std::string& run_dir,
            std::size_t max_scans,
            std::size_t samples,
            const ppi::mapper::MapperConfig& base)
{
  ppi::mapper::MapperConfig config = base;
  config.mode = ppi::mapper::parseMapperMode(mode);
  ppi::mapper::RunOptions ro;
  ro.max_scans = max_scans;
  ro.write_map = false;
  std::ostringstream log;
  ro.log = &log;
  const auto summary = ppi::mapper::runMapper(dataset, config, run_dir, ro);
  Row row;
  row.mode = mode;
  row.scans = summary.scans_processed;
  row.map_points = summary.map_points;
  row.fallbacks = summary.fallbacks;
  std::tie(row.ms_median, row.ms_p99) = bench_real::scanTimes(run_dir + "/scans.csv");
  const auto est = ppi::io::readTum(run_dir + "/trajectory.tum");
  judgeSteps(est, row);
  if (!gt.empty())
    judgeTrajectory(est, gt, up, run_dir, row);
  const auto c = stacked.judge(est, samples);
  row.plane_sigma = c.plane_sigma_m;
  row.entropy = c.entropy;
  return row;
}

} // namespace

using ppi_bench::fmt;

int
main(int argc, char** argv)
{
  pcl_penalty_icp::app::passiveOmpWaitByDefault(argv); // before any thread
  pcl_penalty_icp::app::keepFreedMemoryByDefault();
  CLI::App app{"bench_real: the mapper on the shared real sequences"};
  std::string data = PPI_SHARED_DATA_DIR, out = "bench_real_out";
  std::vector<std::string> grades{"rtk", "float", "single"};
  std::vector<std::string> modes{"prior", "baseline", "penalty-gnss", "penalty"};
  std::size_t max_scans = 0, samples = 20000;
  std::uint64_t seed = 1;
  bool no_kitti = false;
  app.add_option("--data", data, "the shared data folder")->capture_default_str();
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_option("--grades", grades, "receiver grades")->delimiter(',');
  app.add_option("--modes", modes, "mapper modes")->delimiter(',');
  app.add_option("--max-scans",
                 max_scans,
                 "map the first N scans (0: all; a subset "
                 "for a smoke test)");
  app.add_option("--samples", samples, "points evaluated by the crispness metrics")
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the generated streams")
      ->capture_default_str();
  app.add_flag("--no-kitti360", no_kitti, "skip the KITTI-360 sequence");
  std::string map_index
      = ppi::mapper::toString(ppi::mapper::MapperConfig().map_index.type);
  app.add_option("--map-index", map_index, "incremental or rebuild")
      ->check(CLI::IsMember({"incremental", "rebuild"}))
      ->capture_default_str();
  std::string output_drift
      = ppi::mapper::toString(ppi::mapper::MapperConfig().prior.output_drift);
  app.add_option(
         "--output-drift",
         output_drift,
         "prior.output_drift of the penalty modes: none, filtered, smoothed or rigid")
      ->check(CLI::IsMember({"none", "filtered", "smoothed", "rigid"}))
      ->capture_default_str();
  std::string config_path;
  app.add_option(
      "--config",
      config_path,
      "YAML of MapperConfig keys: the base of every run (the mode is set per "
      "run; --map-index and --output-drift override it when given)");
  CLI11_PARSE(app, argc, argv);
  ppi::mapper::MapperConfig base;
  try {
    if (!config_path.empty())
      base = ppi::mapper::loadMapperConfigYaml(config_path);
  } catch (const std::exception& e) {
    std::fprintf(
        stderr, "bench_real: --config %s: %s\n", config_path.c_str(), e.what());
    return 2;
  }
  if (config_path.empty() || app.count("--map-index") > 0)
    base.map_index.type = ppi::mapper::parseMapIndex(map_index);
  if (config_path.empty() || app.count("--output-drift") > 0)
    base.prior.output_drift = ppi::mapper::parseOutputDrift(output_drift);
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  const auto t_start = std::chrono::steady_clock::now();
  const fs::path tmp
      = fs::temp_directory_path() / ("bench_real_streams_" + std::to_string(getpid()));
  std::vector<Row> rows;
  try {
    for (const auto& g : grades)
      ppi::sim::receiverGrade(g); // an unknown grade fails before any work
    for (const auto& m : modes)
      ppi::mapper::parseMapperMode(m);
    ppi::mapper::OutputFolder folder(out, "", std::cerr);
    const std::string root = folder.path();

    // nuScenes keyframes: ground truth, streams per grade.
    ppi::sim::RealSequenceOptions in;
    in.scans = data + "/nuscenes_keyframes";
    in.period = 0.5; // keyframes are ~0.5 s apart (2 Hz), no stamps
    const ppi::sim::RealSequence seq = ppi::sim::openRealSequence(in);
    const std::string nusc = root + "/real_nuscenes";
    fs::create_directories(nusc);
    ppi::io::writeTum(nusc + "/groundtruth.tum", seq.ground_truth);
    // nuScenes localizes in x, y and yaw and sets z to 0 (its devkit's documentation):
    // the ground truth's height is that assumption, not a measurement, so the fixes
    // made from it give none. Checked on the data: a measured 3D track is never within
    // 2 cm RMS of one plane over a drive (receiver noise alone is 1-4 cm vertically).
    const auto plane = ppi::io::fitTrajectoryPlane(seq.ground_truth);
    const bool flat_world = !plane.degenerate && plane.rms_m < kFlatWorldRms;
    std::printf("[nuscenes] ground truth: positions %.1f mm RMS (max %.1f) off one "
                "plane, tilted %.2f deg in the first scan's frame: %s\n",
                1e3 * plane.rms_m,
                1e3 * plane.max_m,
                std::acos(plane.normal.z()) * 180.0 / M_PI,
                flat_world ? "a 2D localization's, the fixes carry no height"
                           : "measured in 3D, the fixes carry its height");
    std::unique_ptr<bench_real::StackedScans> stacked;
    for (const auto& grade : grades) {
      ppi::sim::StreamsConfig sc;
      sc.seed = seed;
      sc.gnss.grade = ppi::sim::receiverGrade(grade);
      sc.ground_truth_height = !flat_world;
      // nuScenes LIDAR_TOP: x right, y forward; the IMU's x is the forward axis.
      sc.extrinsics.T_scan_imu.linear()
          = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const std::string ds_dir = (tmp / ("nuscenes_" + grade)).string();
      ppi::sim::writeStreamsDataset(seq, sc, ds_dir, "nuscenes_" + grade);
      const auto ds = ppi::io::NativeDataset::open(ds_dir);
      if (!stacked) {
        stacked = std::make_unique<bench_real::StackedScans>(
            *ds, kStride, kMinRange, kMaxRange, max_scans);
        Row r;
        r.sequence = "nuscenes";
        r.grade = "-";
        r.mode = "ground-truth";
        r.scans = stacked->size();
        r.ate = r.ate_aligned = r.rpe10 = r.gap = 0.0;
        r.ate_vertical = r.ate_horizontal = 0.0;
        judgeSteps(seq.ground_truth, r);
        const auto c = stacked->judge(seq.ground_truth, samples);
        r.plane_sigma = c.plane_sigma_m;
        r.entropy = c.entropy;
        rows.push_back(r);
      }
      for (const auto& mode : modes) {
        std::printf("[nuscenes] %s %s\n", grade.c_str(), mode.c_str());
        std::fflush(stdout);
        const std::string run = nusc + "/" + grade + "_" + mode;
        Row r = mapAndJudge(*ds,
                            ds->groundTruth(),
                            plane.normal,
                            *stacked,
                            mode,
                            run,
                            max_scans,
                            samples,
                            base);
        r.sequence = "nuscenes";
        r.grade = grade;
        rows.push_back(r);
      }
    }

    // KITTI-360: no ground truth, no GNSS: the baseline's crispness.
    const std::string k360 = data + "/kitti360_0000_3000-3029";
    if (!no_kitti && fs::is_directory(k360)) {
      std::printf("[kitti360] baseline\n");
      std::fflush(stdout);
      const auto ds = ppi::io::openDataset(k360);
      const bench_real::StackedScans ks(*ds, kStride, kMinRange, kMaxRange, max_scans);
      const std::string run = root + "/real_kitti360/baseline";
      Row r = mapAndJudge(*ds,
                          {},
                          Eigen::Vector3d::UnitZ(),
                          ks,
                          "baseline",
                          run,
                          max_scans,
                          samples,
                          base);
      r.sequence = "kitti360";
      r.grade = "-";
      rows.push_back(r);
    }

    ppi::io::CsvTable csv({"sequence",
                           "grade",
                           "mode",
                           "scans",
                           "ate_m",
                           "ate_aligned_m",
                           "ate_horizontal_m",
                           "ate_vertical_m",
                           "rpe10_m",
                           "end_gap_m",
                           "plane_sigma_m",
                           "entropy",
                           "ms_median",
                           "ms_p99",
                           "map_points",
                           "fallbacks",
                           "step_elevation_deg",
                           "step_elevation_sd_deg"});
    std::ostringstream md;
    md << "# bench_real\n\n| sequence | grade | mode | ATE m | ATE aligned m | ATE "
          "horizontal m | ATE vertical m | RPE/10 m "
          "| end gap m | plane sigma cm | entropy | ms median | ms p99 | map points | "
          "fallbacks | step elevation deg (sd) |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::printf(
        "\n%-9s %-6s %-13s %7s %7s %7s %7s %7s %7s %7s %8s %7s %7s %8s %4s %12s\n",
        "sequence",
        "grade",
        "mode",
        "ATE",
        "ATEal",
        "ATEh",
        "ATEv",
        "RPE10",
        "gap",
        "sigma_cm",
        "entropy",
        "ms_med",
        "ms_p99",
        "points",
        "fb",
        "elev_deg(sd)");
    for (const Row& r : rows) {
      csv.row() << r.sequence << r.grade << r.mode << r.scans << r.ate << r.ate_aligned
                << r.ate_horizontal << r.ate_vertical << r.rpe10 << r.gap
                << r.plane_sigma << r.entropy << r.ms_median << r.ms_p99 << r.map_points
                << r.fallbacks << r.elevation_deg << r.elevation_sd_deg;
      const std::string elevation
          = fmt(r.elevation_deg, 2) + " (" + fmt(r.elevation_sd_deg, 2) + ")";
      md << "| " << r.sequence << " | " << r.grade << " | " << r.mode << " | "
         << fmt(r.ate, 3) << " | " << fmt(r.ate_aligned, 3) << " | "
         << fmt(r.ate_horizontal, 3) << " | " << fmt(r.ate_vertical, 3) << " | "
         << fmt(r.rpe10, 3) << " | " << fmt(r.gap, 3) << " | "
         << fmt(100 * r.plane_sigma, 2) << " | " << fmt(r.entropy, 3) << " | "
         << fmt(r.ms_median, 1) << " | " << fmt(r.ms_p99, 1) << " | " << r.map_points
         << " | " << r.fallbacks << " | " << elevation << " |\n";
      std::printf(
          "%-9s %-6s %-13s %7s %7s %7s %7s %7s %7s %7s %8s %7s %7s %8zu %4zu %12s\n",
          r.sequence.c_str(),
          r.grade.c_str(),
          r.mode.c_str(),
          fmt(r.ate, 3).c_str(),
          fmt(r.ate_aligned, 3).c_str(),
          fmt(r.ate_horizontal, 3).c_str(),
          fmt(r.ate_vertical, 3).c_str(),
          fmt(r.rpe10, 3).c_str(),
          fmt(r.gap, 3).c_str(),
          fmt(100 * r.plane_sigma, 2).c_str(),
          fmt(r.entropy, 3).c_str(),
          fmt(r.ms_median, 1).c_str(),
          fmt(r.ms_p99, 1).c_str(),
          r.map_points,
          r.fallbacks,
          elevation.c_str());
    }
    const double elapsed
        = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start)
              .count();
    md << "\nRun time " << fmt(elapsed, 1) << " s.\n";
    csv.save(root + "/bench_real.csv");
    ppi::io::writeTextAtomically(root + "/bench_real.md", md.str());
    folder.commit();
    std::printf(
        "wrote %s/bench_real.csv and bench_real.md (%.1f s)\n", out.c_str(), elapsed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_real: %s\n", e.what());
    fs::remove_all(tmp);
    return 1;
  }
  fs::remove_all(tmp);
  return 0;
}
