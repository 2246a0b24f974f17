/**
 * \file penalty_mapper.cpp
 * \brief The project's main job: maps a dataset in one of the four configurations of
 *        Babin et al. (FSR 2019) and writes map.pcd, trajectory.tum, scans.csv and
 *        summary.txt.
 *
 * \code
 * penalty_mapper                                   # simulate `mini`, map it (penalty)
 * penalty_mapper --dataset /data/lake --mode baseline --out /tmp/lake_baseline
 * penalty_mapper --dataset drive.bag --config mapper.yaml --every 2
 * \endcode
 */
#include <pcl_penalty_icp/app/cli_checks.h>
#include <pcl_penalty_icp/app/malloc_policy.h>
#include <pcl_penalty_icp/app/omp_wait_policy.h>
#include <pcl_penalty_icp/app/progress_display.h>
#include <pcl_penalty_icp/app/sigint_stop.h>
#include <pcl_penalty_icp/io/open_dataset.h>
#include <pcl_penalty_icp/mapper/output_folder.h>
#include <pcl_penalty_icp/mapper/run_mapper.h>
#include <pcl_penalty_icp/sim/simulate_dataset.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <unistd.h>

int
main(int argc, char** argv)
{
  pcl_penalty_icp::app::passiveOmpWaitByDefault(argv); // before any thread
  pcl_penalty_icp::app::keepFreedMemoryByDefault();
  namespace fs = std::filesystem;
  namespace mp = pcl_penalty_icp::mapper;
  namespace io = pcl_penalty_icp::io;
  namespace ppi_app = pcl_penalty_icp::app;
  CLI::App app{"Penalty ICP mapper (Babin et al., FSR 2019). Without --dataset it "
               "simulates the built-in `mini` forest and maps it."};
  std::string dataset_path, mode = "penalty", config_path, out;
  std::string preset = "mini";
  std::uint64_t seed = 1;
  std::size_t every = 1, first = 0, max_scans = 0;
  double epsilon = 0, r_max = 0, voxel = 0;
  bool no_map = false, quiet = false, online_heading = false;
  io::OpenDatasetOptions open_options;
  app.add_option("--dataset",
                 dataset_path,
                 "dataset folder (native, KITTI raw, scan folder) or ROS bag");
  app.add_option("--mode", mode, "prior | baseline | penalty-gnss | penalty")
      ->capture_default_str();
  app.add_option("--config", config_path, "YAML file of MapperConfig keys");
  app.add_option("--out", out, "output folder (default: ./penalty_mapper_out)");
  constexpr std::uint64_t kMaxCount = 1000000000000ull;
  app.add_option("--every", every, "map one scan in N")
      ->capture_default_str()
      ->check(ppi_app::count(1, kMaxCount));
  app.add_option("--first", first, "first scan index")
      ->capture_default_str()
      ->check(ppi_app::count(0, kMaxCount));
  app.add_option("--max-scans", max_scans, "stop after this many scans (0 = all)")
      ->check(ppi_app::count(0, kMaxCount));
  // Each overrides its config key only when given; the config's bounds apply.
  app.add_option("--epsilon", epsilon, "m, map density (overrides the config)")
      ->check(ppi_app::positiveReal());
  app.add_option("--r-max", r_max, "m, cut-map radius; <= 0: whole map (overrides)")
      ->check(ppi_app::finiteReal());
  app.add_option("--voxel", voxel, "m, scan voxel leaf (overrides)")
      ->check(ppi_app::positiveReal());
  app.add_option("--preset", preset, "simulated preset when no --dataset is given")
      ->capture_default_str();
  app.add_option("--seed", seed, "simulation seed")
      ->capture_default_str()
      ->check(ppi_app::count(0, UINT64_MAX));
  app.add_option(
      "--lidar-topic", open_options.bag.points_topic, "ROS bag PointCloud2 topic");
  app.add_option(
      "--gnss-topic", open_options.bag.gnss_topic, "ROS bag NavSatFix topic");
  app.add_option("--imu-topic", open_options.bag.imu_topic, "ROS bag Imu topic");
  app.add_flag("--no-map", no_map, "do not write map.pcd");
  app.add_flag("--online-heading",
               online_heading,
               "estimate the heading offset online instead of from the whole streams");
  app.add_flag("-q,--quiet", quiet, "no progress output");
  CLI11_PARSE(app, argc, argv);

  try {
    mp::MapperConfig config;
    if (!config_path.empty())
      config = mp::loadMapperConfigYaml(config_path);
    if (app.count("--mode") || config_path.empty())
      config.mode = mp::parseMapperMode(mode);
    if (app.count("--epsilon"))
      config.map.epsilon = epsilon;
    if (app.count("--r-max"))
      config.map.r_max = r_max;
    if (app.count("--voxel"))
      config.scan.voxel_leaf = voxel;
    try {
      config.validate();
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string(e.what())
                               + " (with --epsilon, --voxel, --r-max applied)");
    }
    if (out.empty())
      out = "penalty_mapper_out";
    // Ctrl-C or SIGTERM ends the run after the current scan; what was mapped is still
    // written (and marked incomplete).
    const pcl_penalty_icp::app::SigintStop stop;
    // The run writes into a temporary sibling of `out` that replaces it at the end.
    mp::OutputFolder folder(out, dataset_path, std::cerr);

    if (dataset_path.empty()) {
      auto sim_config = pcl_penalty_icp::sim::presetConfig(preset);
      sim_config.seed = seed;
      dataset_path = (fs::path(folder.path()) / ("sim_" + preset)).string();
      std::cout << "No --dataset: simulating the built-in '" << preset
                << "' preset into " << dataset_path << "\n";
      const auto t0 = std::chrono::steady_clock::now();
      const auto s = pcl_penalty_icp::sim::simulateDataset(sim_config, dataset_path);
      std::cout << "simulated " << s.scans_written << " scans, " << s.route_length_m
                << " m of route in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                       .count()
                << " s\n";
    }
    const io::Dataset::Ptr dataset = io::openDataset(dataset_path, open_options);
    std::cout << dataset->info().summary() << "\n";
    std::cout << "mode " << mp::toString(config.mode) << ", epsilon "
              << config.map.epsilon << " m, r_max " << config.map.r_max << " m, every "
              << every << " scan(s)\n";

    mp::RunOptions options;
    options.every_n = every;
    options.first = first;
    options.max_scans = max_scans;
    options.write_map = !no_map;
    options.heading_from_streams = !online_heading;
    pcl_penalty_icp::app::ProgressDisplay progress(std::cerr, isatty(fileno(stderr)));
    if (!quiet)
      options.on_progress = std::ref(progress);
    options.stop = &stop.flag();
    const mp::RunSummary summary
        = mp::runMapper(*dataset, config, folder.path(), options);
    folder.commit();
    std::cout << summary.text();
    std::cout << "wrote " << folder.finalPath() << "/{"
              << (options.write_map && summary.map_points > 0 ? "map.pcd," : "")
              << "trajectory.tum,scans.csv,summary.txt}"
              << (summary.interrupted ? " (interrupted: incomplete)" : "") << "\n";
    // The shell's convention for a run ended by a signal: 128 + its number.
    return summary.interrupted ? 128 + (stop.signal() ? stop.signal() : SIGINT) : 0;
  } catch (const std::exception& e) {
    std::cerr << "penalty_mapper: " << e.what() << "\n";
    return 1;
  }
}
