/**
 * \file bench_mapper.cpp
 * \brief Mapper time per scan over a run (the paper's timing figure) with the
 *        incremental cut map and with the naive one (the cut map's kd-tree and
 *        Gaussians rebuilt every map_index.rebuild_distance), side by side in one run
 * on the same simulated dataset: median, p90, p99 and max per scan, the share of scans
 * over real time, how each grows with the map, and bytes per map point.
 *
 * \code
 * bench_mapper --preset mini --every 4 --csv bench_mapper.csv
 * \endcode
 * Targets (issue #15, 2 cores): incremental median <= 15 ms, p99 <= 40 ms, no scan
 * over 100 ms; the last 10% of scans (after the first 50 m) at most 1.3x the first
 * 10%; at most 32 bytes per map point.
 */
#include <pcl_penalty_icp/app/malloc_policy.h>
#include <pcl_penalty_icp/app/omp_wait_policy.h>
#include <pcl_penalty_icp/io/csv_table.h>
#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/mapper/mapper.h>
#include <pcl_penalty_icp/sim/simulate_dataset.h>

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
namespace mp = pcl_penalty_icp::mapper;
namespace io = pcl_penalty_icp::io;

double
median(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double
quantile(std::vector<double> v, double q)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

struct Run
{
  std::string label;
  std::size_t cut_bytes = 0; ///< the cut map's own copies at the end (incremental)
  std::vector<mp::ScanReport> reports;
  std::vector<double> distance; ///< m travelled at each scan
  std::size_t map_points = 0;
  std::size_t map_bytes = 0;
  std::size_t fallbacks = 0;
};

Run
mapDataset(const io::NativeDataset& ds,
           mp::MapperConfig config,
           double r_max,
           mp::MapIndex index,
           std::size_t max_scans,
           const std::string& label)
{
  config.map.r_max = r_max;
  config.map_index.type = index;
  mp::Mapper mapper(config, ds.info().extrinsics);
  if (const auto d = mp::estimateHeadingOffset(ds.gnss(), ds.imu(), config.prior))
    mapper.setHeadingOffset(*d);
  Run run;
  run.label = label;
  double dist = 0.0;
  const std::size_t n = max_scans ? std::min(max_scans, ds.size()) : ds.size();
  for (std::size_t i = 0; i < n; ++i) {
    run.reports.push_back(mapper.process(ds.frame(i)));
    const auto& T = mapper.trajectory();
    if (T.size() > 1)
      dist += (T[T.size() - 1].pose.translation() - T[T.size() - 2].pose.translation())
                  .norm();
    run.distance.push_back(dist);
    if (i % 50 == 0)
      std::cerr << label << ": scan " << i << "/" << n << "  map " << mapper.mapSize()
                << "  cut " << run.reports.back().points_in_cut_map << "\n";
  }
  run.map_points = mapper.mapSize();
  run.map_bytes = mapper.mapMemoryBytes();
  run.cut_bytes = mapper.cutMapMemoryBytes();
  run.fallbacks = mapper.fallbacks();
  return run;
}

double
total(const mp::ScanReport& r)
{
  return r.time_predict_ms + r.time_register_ms + r.time_update_ms;
}

/// `stat` (median or mean) of `value` over the first and last 10% of the scans after
/// the first 50 m.
template <typename F>
std::pair<double, double>
flatness(const Run& run, F value, double (*stat)(std::vector<double>) = median)
{
  std::vector<double> t;
  for (std::size_t i = 0; i < run.reports.size(); ++i)
    if (run.distance[i] >= 50.0)
      t.push_back(value(run.reports[i]));
  if (t.size() < 20)
    return {0.0, 0.0};
  const std::size_t k = t.size() / 10;
  return {stat({t.begin(), t.begin() + k}), stat({t.end() - k, t.end()})};
}

} // namespace

int
main(int argc, char** argv)
{
  pcl_penalty_icp::app::passiveOmpWaitByDefault(argv); // before any thread
  pcl_penalty_icp::app::keepFreedMemoryByDefault();
  std::string preset = "lake", csv = "bench_mapper.csv", work, yaml;
  int every = 5;
  std::size_t max_scans = 0;
  bool no_cut_run = true;
  double real_time_ms = 100.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc)
        throw std::runtime_error("missing value after " + a);
      return argv[++i];
    };
    if (a == "--preset")
      preset = next();
    else if (a == "--every")
      every = std::stoi(next());
    else if (a == "--max-scans")
      max_scans = std::stoul(next());
    else if (a == "--csv")
      csv = next();
    else if (a == "--work")
      work = next();
    else if (a == "--config")
      yaml = next();
    else if (a == "--skip-no-cut")
      no_cut_run = false;
    else if (a == "--real-time-ms")
      real_time_ms = std::stod(next());
    else {
      std::cerr << "usage: bench_mapper [--preset lake] [--every 5] [--max-scans N] "
                   "[--csv file] [--work dir] [--config mapper.yaml] [--skip-no-cut] "
                   "[--real-time-ms 100]\n";
      return 2;
    }
  }
  if (work.empty())
    work = (fs::temp_directory_path()
            / ("bench_mapper_" + preset + "_" + std::to_string(every)))
               .string();
  const std::string dir = work + "/dataset";
  if (!io::NativeDataset::looksLike(dir)) {
    auto config = pcl_penalty_icp::sim::presetConfig(preset);
    config.every_n = every;
    std::cerr << "simulating " << preset << " (one scan in " << every << ") into "
              << dir << "\n";
    pcl_penalty_icp::sim::simulateDataset(config, dir);
  }
  const auto ds = io::NativeDataset::open(dir);
  mp::MapperConfig config;
  config.mode = mp::MapperMode::Penalty;
  if (!yaml.empty())
    config = mp::loadMapperConfigYaml(yaml);
  if (!(real_time_ms > 0.0) || every < 1)
    throw std::runtime_error("--real-time-ms must be > 0 and --every >= 1");
  std::vector<Run> runs;
  const std::string cut
      = " r_max=" + std::to_string(static_cast<int>(config.map.r_max)) + "m";
  runs.push_back(mapDataset(*ds,
                            config,
                            config.map.r_max,
                            mp::MapIndex::Incremental,
                            max_scans,
                            "incremental" + cut));
  runs.push_back(mapDataset(*ds,
                            config,
                            config.map.r_max,
                            mp::MapIndex::Rebuild,
                            max_scans,
                            "rebuild" + cut));
  if (no_cut_run)
    runs.push_back(mapDataset(
        *ds, config, 0.0, mp::MapIndex::Incremental, max_scans, "incremental no cut"));

  std::cout << "bench_mapper: preset " << preset << ", one scan in " << every << " ("
            << runs[0].reports.size() << " scans mapped), mode "
            << mp::toString(config.mode) << ", target_leaf " << config.map.target_leaf
            << " m, voxel_leaf " << config.scan.voxel_leaf << " m, rebuild_distance "
            << config.map_index.rebuild_distance << " m, real time " << real_time_ms
            << " ms per scan\n";
  std::cout << std::left << std::setw(26) << "run" << std::right << std::setw(8)
            << "median" << std::setw(7) << "p90" << std::setw(7) << "p99"
            << std::setw(7) << "max" << std::setw(8) << ">real" << std::setw(15)
            << "first/last10%" << std::setw(7) << "ratio" << std::setw(15)
            << "p99 first/last" << std::setw(8) << "cpu" << std::setw(10) << "cut pts"
            << std::setw(10) << "map pts" << std::setw(7) << "B/pt" << std::setw(8)
            << "cut MB" << std::setw(4) << "fb"
            << "\n";
  pcl_penalty_icp::io::CsvTable out({"run",
                                     "index",
                                     "stamp",
                                     "distance_m",
                                     "points_in_scan",
                                     "points_in_cut_map",
                                     "map_size",
                                     "icp_iterations",
                                     "time_predict_ms",
                                     "time_register_ms",
                                     "time_update_ms",
                                     "time_total_ms",
                                     "cpu_ms",
                                     "cut_map_rebuilt",
                                     "fallback"});
  auto pair = [](double a, double b, int precision) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(precision) << a << "/" << b;
    return os.str();
  };
  for (const Run& run : runs) {
    std::vector<double> t, cut_pts, cpu;
    std::size_t over = 0;
    for (const auto& r : run.reports) {
      t.push_back(total(r));
      cut_pts.push_back(double(r.points_in_cut_map));
      cpu.push_back(r.cpu_ms);
      over += total(r) > real_time_ms;
    }
    const auto [first, last] = flatness(run, total);
    const auto [p99_first, p99_last] = flatness(
        run, total, [](std::vector<double> v) { return quantile(std::move(v), 0.99); });
    std::cout << std::left << std::setw(26) << run.label << std::right << std::fixed
              << std::setprecision(1) << std::setw(8) << median(t) << std::setw(7)
              << quantile(t, 0.9) << std::setw(7) << quantile(t, 0.99) << std::setw(7)
              << quantile(t, 1.0) << std::setw(7)
              << 100.0 * double(over) / std::max<std::size_t>(1, t.size()) << "%"
              << std::setw(15) << pair(first, last, 1) << std::setw(7)
              << std::setprecision(2) << (first > 0 ? last / first : 0.0)
              << std::setw(15) << pair(p99_first, p99_last, 1) << std::setw(8)
              << std::setprecision(1) << median(cpu) << std::setw(10)
              << std::setprecision(0) << median(cut_pts) << std::setw(10)
              << run.map_points << std::setw(7) << std::setprecision(1)
              << double(run.map_bytes) / std::max<std::size_t>(1, run.map_points)
              << std::setw(8) << double(run.cut_bytes) / 1e6 << std::setw(4)
              << run.fallbacks << "\n";
    for (std::size_t i = 0; i < run.reports.size(); ++i) {
      const auto& r = run.reports[i];
      out.row() << run.label << r.index
                << pcl_penalty_icp::io::CsvTable::digits(r.stamp, 15) << run.distance[i]
                << r.points_in_scan << r.points_in_cut_map << r.map_size
                << r.icp_iterations << r.time_predict_ms << r.time_register_ms
                << r.time_update_ms << total(r) << r.cpu_ms << r.cut_map_rebuilt
                << r.fallback;
    }
  }
  // Growth with the map: the median and p99 per quarter of the run (by map size).
  std::cout << "\nby map size (median / p99 ms per scan, per quarter of the run):\n";
  for (const Run& run : runs) {
    std::cout << std::left << std::setw(26) << run.label << std::right;
    const std::size_t n = run.reports.size();
    for (std::size_t q = 0; q < 4 && n >= 4; ++q) {
      std::vector<double> t;
      for (std::size_t i = q * n / 4; i < (q + 1) * n / 4; ++i)
        t.push_back(total(run.reports[i]));
      std::ostringstream head;
      head << "  " << std::fixed << std::setprecision(1)
           << double(run.reports[(q + 1) * n / 4 - 1].map_size) / 1e6 << "M: ";
      std::cout << head.str() << pair(median(t), quantile(t, 0.99), 1);
    }
    std::cout << "\n";
  }
  std::cout
      << "ms per scan, wall time (predict + register + update); >real: share of scans "
         "over real time; cpu: median process CPU time (all threads). first/last10%: "
         "medians over the scans after the first 50 m; ratio = last/first. B/pt: the "
         "map's bytes per map point; cut MB: the incremental cut map's own copies "
         "(bounded by r_max, not by the map).\n"
         "targets: incremental median <= 15 ms, p99 <= 40 ms, max <= 100 ms, ratio <= "
         "1.3, <= 32 B/point\n";
  out.save(csv);
  std::cout << "wrote " << csv << "\n";
  return 0;
}
