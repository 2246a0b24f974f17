// Generation time of the simulated datasets: `mini` (every scan) and `lake` (every
// 5th scan), scans per second and dataset size; also the bare ray-casting cost of one
// full RS-16 scan in the open and in the dense forest.
//
//   bench_simulator [--csv bench_simulator.csv] [--out DIR] [--quick] [--keep]
//
// --quick generates only the first 100 written scans of each preset.
#include <pcl_penalty_icp/io/csv_table.h>
#include <pcl_penalty_icp/sim/simulate_dataset.h>
#include <pcl_penalty_icp/sim/simulation.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sim = pcl_penalty_icp::sim;

namespace {

struct Row
{
  std::string what;
  int every_n = 1;
  std::size_t scans = 0;
  std::size_t points = 0;
  double seconds = 0.0;
  double megabytes = 0.0;
  double sim_seconds = 0.0;
};

} // namespace

int
main(int argc, char** argv)
{
  std::string csv = "bench_simulator.csv";
  std::string out
      = (std::filesystem::temp_directory_path() / "ppi_bench_simulator").string();
  bool quick = false, keep = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--csv" && i + 1 < argc)
      csv = argv[++i];
    else if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--quick")
      quick = true;
    else if (a == "--keep")
      keep = true;
    else {
      std::fprintf(
          stderr, "usage: %s [--csv FILE] [--out DIR] [--quick] [--keep]\n", argv[0]);
      return 2;
    }
  }
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  std::vector<Row> rows;

  // Bare ray casting: one scan on the open shore and one in the dense trail of mini.
  {
    const sim::Simulation s(sim::presetConfig("mini"));
    for (int leg : {0, 3}) {
      const double t = s.trajectory().stampAtArcLength(
          0.5 * (s.route().legStart(leg) + s.route().legEnd(leg)));
      const auto i = static_cast<std::size_t>((t - s.config().start_stamp) * 10.0);
      const int reps = 10;
      std::size_t points = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < reps; ++r)
        points += s.scan(i).cloud.size();
      const double dt
          = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                .count();
      Row row;
      row.what = std::string("raycast 1 scan (") + (leg == 0 ? "open" : "dense") + ")";
      row.scans = reps;
      row.points = points / reps;
      row.seconds = dt / reps;
      rows.push_back(row);
    }
  }

  // Whole datasets.
  for (const auto& [preset, every] :
       std::vector<std::pair<std::string, int>>{{"mini", 1}, {"lake", 5}}) {
    sim::SimulationConfig config = sim::presetConfig(preset);
    config.every_n = every;
    if (quick)
      config.max_scans = 100;
    const std::string dir = out + "/" + preset;
    std::filesystem::remove_all(dir);
    const sim::SimulationSummary s = sim::simulateDataset(config, dir);
    Row row;
    row.what = "dataset " + preset;
    row.every_n = every;
    row.scans = s.scans_written;
    row.points = s.points_written;
    row.seconds = s.elapsed_s;
    row.megabytes = s.bytes_on_disk / 1e6;
    row.sim_seconds = s.duration_s;
    rows.push_back(row);
    if (!keep)
      std::filesystem::remove_all(dir);
  }

  std::printf("bench_simulator (%d threads%s)\n", threads, quick ? ", quick" : "");
  std::printf("%-26s %6s %7s %11s %10s %10s %10s %10s\n",
              "what",
              "every",
              "scans",
              "points",
              "time_s",
              "scans/s",
              "size_MB",
              "sim_time_s");
  pcl_penalty_icp::io::CsvTable s({"what",
                                   "every_n",
                                   "scans",
                                   "points",
                                   "time_s",
                                   "scans_per_s",
                                   "size_mb",
                                   "simulated_s",
                                   "threads"});
  for (const Row& r : rows) {
    const double rate
        = r.what.rfind("raycast", 0) == 0 ? 1.0 / r.seconds : r.scans / r.seconds;
    std::printf("%-26s %6d %7zu %11zu %10.3f %10.2f %10.1f %10.1f\n",
                r.what.c_str(),
                r.every_n,
                r.scans,
                r.points,
                r.seconds,
                rate,
                r.megabytes,
                r.sim_seconds);
    s.row() << r.what << r.every_n << r.scans << r.points << r.seconds << rate
            << r.megabytes << r.sim_seconds << threads;
  }
  std::printf("(targets: mini < 30 s, lake every 5th < 300 s on 2 cores)\n");
  s.save(csv);
  std::printf("wrote %s\n", csv.c_str());
  return 0;
}
