/**
 * \file bench_mapper.cpp
 * \brief Mapper time per scan over a run with and without the cut map (the paper's
 *        timing figure), cut-map size, map size and bytes per map point, on the
 *        simulated `lake` preset (one scan in N, stated in the output).
 *
 * \code
 * bench_mapper --preset lake --every 5 --csv bench_mapper.csv
 * \endcode
 * Targets: with the cut, the median time of the last 10% of scans is at most
 * 1.3x that of the first 10% after the first 50 m, while without it grows; median time
 * per scan under 50 ms (2x the lidar's 10 Hz); at most 48 bytes per map point.
 */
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

struct Run
{
  std::string label;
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
           std::size_t max_scans,
           const char* label)
{
  config.r_max = r_max;
  mp::Mapper mapper(config, ds.info().extrinsics);
  if (const auto d = mp::estimateHeadingOffset(ds.gnss(), ds.imu(), config))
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
  run.fallbacks = mapper.fallbacks();
  return run;
}

double
total(const mp::ScanReport& r)
{
  return r.time_predict_ms + r.time_register_ms + r.time_update_ms;
}

double
mean(std::vector<double> v)
{
  double sum = 0.0;
  for (double x : v)
    sum += x;
  return v.empty() ? 0.0 : sum / v.size();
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
  std::string preset = "lake", csv = "bench_mapper.csv", work, yaml;
  int every = 5;
  std::size_t max_scans = 0;
  bool no_cut_run = true;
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
    else {
      std::cerr << "usage: bench_mapper [--preset lake] [--every 5] [--max-scans N] "
                   "[--csv file] [--work dir] [--config mapper.yaml] [--skip-no-cut]\n";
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
  std::vector<Run> runs;
  const std::string cut_label
      = "cut r_max=" + std::to_string(static_cast<int>(config.r_max)) + "m";
  runs.push_back(mapDataset(*ds, config, config.r_max, max_scans, cut_label.c_str()));
  if (no_cut_run)
    runs.push_back(mapDataset(*ds, config, 0.0, max_scans, "no cut (whole map)"));

  std::cout << "bench_mapper: preset " << preset << ", one scan in " << every << " ("
            << runs[0].reports.size() << " scans mapped), mode "
            << mp::toString(config.mode) << ", target_leaf " << config.target_leaf
            << " m, voxel_leaf " << config.voxel_leaf << " m, rebuild_distance "
            << config.rebuild_distance << " m\n";
  std::cout << std::left << std::setw(20) << "run" << std::right << std::setw(8)
            << "median" << std::setw(15) << "first/last10%" << std::setw(7) << "ratio"
            << std::setw(7) << "mean" << std::setw(15) << "first/last10%"
            << std::setw(8) << "cpu" << std::setw(15) << "first/last10%"
            << std::setw(10) << "cut pts" << std::setw(18) << "first/last10%"
            << std::setw(10) << "map pts" << std::setw(7) << "B/pt" << std::setw(4)
            << "fb"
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
  for (const Run& run : runs) {
    std::vector<double> t, cut;
    for (const auto& r : run.reports) {
      t.push_back(total(r));
      cut.push_back(double(r.points_in_cut_map));
    }
    const auto [first, last] = flatness(run, total);
    const auto [mean_first, mean_last] = flatness(run, total, mean);
    const auto [cut_first, cut_last] = flatness(
        run, [](const mp::ScanReport& r) { return double(r.points_in_cut_map); });
    std::vector<double> cpu;
    for (const auto& r : run.reports)
      cpu.push_back(r.cpu_ms);
    const auto [cpu_first, cpu_last]
        = flatness(run, [](const mp::ScanReport& r) { return r.cpu_ms; });
    auto pair = [](double a, double b, int precision) {
      std::ostringstream os;
      os << std::fixed << std::setprecision(precision) << a << "/" << b;
      return os.str();
    };
    std::cout << std::left << std::setw(20) << run.label << std::right << std::fixed
              << std::setprecision(1) << std::setw(8) << median(t) << std::setw(15)
              << pair(first, last, 1) << std::setw(7) << std::setprecision(2)
              << (first > 0 ? last / first : 0.0) << std::setw(7)
              << std::setprecision(1) << mean(t) << std::setw(15)
              << pair(mean_first, mean_last, 1) << std::setw(8) << median(cpu)
              << std::setw(15) << pair(cpu_first, cpu_last, 1) << std::setw(10)
              << std::setprecision(0) << median(cut) << std::setw(18)
              << pair(cut_first, cut_last, 0) << std::setw(10) << run.map_points
              << std::setw(7) << std::setprecision(1)
              << double(run.map_bytes) / std::max<std::size_t>(1, run.map_points)
              << std::setw(4) << run.fallbacks << "\n";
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
  std::cout
      << "ms per scan. median, mean: wall time; cpu: median process CPU time (all "
         "threads), which other processes' load hardly changes. first/last10%: over "
         "the scans after the first 50 m; ratio = last/first of the medians. The mean "
         "includes the cut-map rebuilds (one scan in several), which the median "
         "hides: without the cut they grow with the map.\n"
         "targets: ratio <= 1.3 with the cut (grows without), median <= 50 ms, <= 48 "
         "B/point\n";
  out.save(csv);
  std::cout << "wrote " << csv << "\n";
  return 0;
}
