/**
 * \file simulate_forest.cpp
 * \brief Writes a simulated subarctic forest dataset (lidar + GNSS + IMU + ground
 *        truth) in the project's native format.
 *
 * \code
 * simulate_forest --preset mini --seed 1 --every 1 --out /tmp/mini
 * \endcode
 */
#include <pcl_penalty_icp/app/cli_checks.h>
#include <pcl_penalty_icp/app/malloc_policy.h>
#include <pcl_penalty_icp/app/omp_wait_policy.h>
#include <pcl_penalty_icp/sim/simulate_dataset.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

int
main(int argc, char** argv)
{
  pcl_penalty_icp::app::passiveOmpWaitByDefault(argv); // before any thread
  pcl_penalty_icp::app::keepFreedMemoryByDefault();
  namespace sim = pcl_penalty_icp::sim;
  CLI::App app{"Simulate a subarctic forest dataset (RS-16 lidar, RTK GNSS, IMU)"};
  std::string preset = "mini";
  std::string out;
  std::uint64_t seed = 1;
  int every = 1;
  std::size_t max_scans = 0;
  double snow = 0.0;
  double yaw_offset = 0.0;
  namespace ppi_app = pcl_penalty_icp::app;
  bool distortion = true;
  bool optimistic = false;
  bool quiet = false;
  std::string name;
  app.add_option("--preset", preset, "mini, lake, forest or skidoo")
      ->capture_default_str();
  app.add_option("--seed", seed, "random seed (same seed, same bytes)")
      ->capture_default_str()
      ->check(ppi_app::count(0, UINT64_MAX));
  app.add_option("--every", every, "write one scan in N")
      ->capture_default_str()
      ->check(ppi_app::count(1, 1000000));
  app.add_option("--out", out, "output dataset folder")->required();
  app.add_option("--max-scans", max_scans, "stop after this many scans (0 = all)")
      ->check(ppi_app::count(0, 1000000000000ull));
  app.add_option("--name", name, "dataset name (default sim_<preset>)");
  // Each overrides the preset only when given.
  app.add_option("--snow", snow, "falling-snow returns, probability per ray")
      ->check(ppi_app::finiteReal(0.0, 1.0));
  app.add_option("--yaw-offset", yaw_offset, "magnetometer heading offset, deg")
      ->check(ppi_app::finiteReal(-360.0, 360.0));
  app.add_flag("--motion-distortion,!--no-motion-distortion",
               distortion,
               "per-column poses + per-point times (default on; "
               "--no-motion-distortion: every column from the stamp's pose)");
  app.add_flag("--optimistic-gnss", optimistic, "report GNSS covariance too small");
  app.add_flag("-q,--quiet", quiet, "no progress output");
  CLI11_PARSE(app, argc, argv);

  try {
    sim::SimulationConfig config = sim::presetConfig(preset);
    config.seed = seed;
    config.every_n = every;
    config.max_scans = max_scans;
    config.motion_distortion = distortion;
    config.gnss.optimistic = optimistic;
    if (!name.empty())
      config.name = name;
    if (app.count("--snow"))
      config.snow_rate = snow;
    if (app.count("--yaw-offset"))
      config.imu.yaw_offset_deg = yaw_offset;
    const sim::ProgressFn progress = [quiet](std::size_t done, std::size_t total) {
      if (!quiet && (done % 50 == 0 || done == total))
        std::fprintf(stderr, "\r[simulate_forest] scan %zu / %zu", done, total);
      if (!quiet && done == total)
        std::fprintf(stderr, "\n");
    };
    const sim::SimulationSummary s = sim::simulateDataset(config, out, progress);
    std::cout << "dataset        " << s.out_dir << "\n"
              << "preset / seed  " << s.preset << " / " << s.seed << "\n"
              << "route          " << s.route_length_m << " m, " << s.duration_s
              << " s simulated\n"
              << "scans          " << s.scans_written << " written of "
              << s.scans_in_run << " (every " << every << ")\n"
              << "points         " << s.points_written << "\n"
              << "gnss / imu     " << s.gnss_records << " / " << s.imu_records
              << " records\n"
              << "size on disk   " << s.bytes_on_disk / 1e6 << " MB\n"
              << "generated in   " << s.elapsed_s << " s ("
              << s.scans_written / std::max(1e-9, s.elapsed_s) << " scans/s)\n";
  } catch (const std::exception& e) {
    std::cerr << "[simulate_forest] error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
