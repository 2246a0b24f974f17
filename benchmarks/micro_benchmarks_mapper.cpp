// micro_benchmarks_mapper: Google Benchmark timings of the mapper's map index: epsilon
// insertion (LocalMap::insert: every point looks up the 27 epsilon voxels around it)
// and cut-map extraction (LocalMap::gatherTarget within r_max, and a full
// CutMap::update: gather + kd-tree + Gaussians) on a synthetic forest-like map (sloped
// ground with a wave, vertical trunks every 6 m) filled from scans along a 100 m line.
//
//   micro_benchmarks_mapper [--benchmark_filter=REGEX]
#include <pcl_penalty_icp/mapper/cut_map.h>
#include <pcl_penalty_icp/mapper/local_map.h>
#include <pcl_penalty_icp/mapper/mapper_config.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
namespace mapper = pcl_penalty_icp::mapper;

double
ground(double x, double y)
{
  return 0.02 * x + 0.5 * std::sin(y / 7.0);
}

/// A synthetic scan of `n` points around `sensor` (xy) within `range` m: 70% ground,
/// 30% trunk surfaces (radius 0.15 m, every 6 m, 8 m tall), 2 cm noise.
Cloud
syntheticScan(double sx, double sy, double range, std::size_t n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  Cloud c;
  c.reserve(n);
  while (c.size() < n) {
    const double r = range * std::sqrt(u(rng)), a = 2 * M_PI * u(rng);
    double x = sx + r * std::cos(a), y = sy + r * std::sin(a), z;
    if (u(rng) < 0.7) {
      z = ground(x, y);
    } else {
      const double tx = 6.0 * std::round(x / 6.0), ty = 6.0 * std::round(y / 6.0);
      const double b = 2 * M_PI * u(rng);
      x = tx + 0.15 * std::cos(b);
      y = ty + 0.15 * std::sin(b);
      z = ground(tx, ty) + 8.0 * u(rng);
    }
    c.push_back(pcl::PointXYZ(static_cast<float>(x + noise(rng)),
                              static_cast<float>(y + noise(rng)),
                              static_cast<float>(z + noise(rng))));
  }
  return c;
}

mapper::MapperConfig
config(double r_max)
{
  mapper::MapperConfig c;
  c.map.epsilon = 0.05;
  c.map.r_max = r_max;
  return c;
}

/// A map filled with `scans` scans of 30k points every 2.5 m along x (built once).
mapper::LocalMap&
filledMap(int scans)
{
  static std::map<int, std::unique_ptr<mapper::LocalMap>> cache;
  auto& m = cache[scans];
  if (!m) {
    const mapper::MapperConfig c = config(100.0);
    m = std::make_unique<mapper::LocalMap>(c.map, c.parallelism);
    for (int i = 0; i < scans; ++i)
      m->insert(syntheticScan(2.5 * i, 0.0, 60.0, 30000, 100 + i));
  }
  return *m;
}

// Re-inserting a scan already in the map: every point is rejected (pure lookup cost).
void
BM_EpsilonInsertRejected(benchmark::State& state)
{
  const mapper::MapperConfig c = config(100.0);
  mapper::LocalMap map(c.map, c.parallelism);
  const Cloud scan = syntheticScan(0, 0, 60.0, 30000, 1);
  map.insert(scan);
  for (auto _ : state)
    benchmark::DoNotOptimize(map.insert(scan));
  state.SetItemsProcessed(state.iterations() * scan.size());
  state.counters["map_points"] = static_cast<double>(map.size());
}
BENCHMARK(BM_EpsilonInsertRejected)->Unit(benchmark::kMillisecond);

// Inserting fresh scans into a growing map (the mapper's step 3).
void
BM_EpsilonInsertFresh(benchmark::State& state)
{
  const mapper::MapperConfig c = config(100.0);
  mapper::LocalMap map(c.map, c.parallelism);
  unsigned seed = 1;
  std::size_t inserted = 0, offered = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const Cloud scan = syntheticScan(0.5 * seed, 0, 60.0, 30000, seed);
    ++seed;
    state.ResumeTiming();
    inserted += map.insert(scan);
    offered += scan.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(offered));
  state.counters["map_points"] = static_cast<double>(map.size());
  state.counters["inserted_ratio"] = offered ? double(inserted) / offered : 0.0;
  state.counters["bytes_per_point"]
      = map.size() ? double(map.memoryBytes()) / map.size() : 0.0;
}
BENCHMARK(BM_EpsilonInsertFresh)->Unit(benchmark::kMillisecond)->Iterations(40);

// Gathering the registration points within the cut radius (Arg: radius in m; 0 = the
// whole map, as without r_max).
void
BM_CutMapGather(benchmark::State& state)
{
  mapper::LocalMap& map = filledMap(40);
  const double radius = static_cast<double>(state.range(0));
  Cloud cloud;
  std::vector<mapper::TargetRef> refs;
  for (auto _ : state) {
    map.gatherTarget(Eigen::Vector3d(50, 0, 0), radius, cloud, refs);
    benchmark::DoNotOptimize(cloud.data());
  }
  state.counters["cut_points"] = static_cast<double>(cloud.size());
  state.counters["map_points"] = static_cast<double>(map.size());
  state.counters["map_targets"] = static_cast<double>(map.targetSize());
}
BENCHMARK(BM_CutMapGather)
    ->Arg(30)
    ->Arg(60)
    ->Arg(100)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond);

// A full cut-map rebuild (gather + kd-tree + Gaussians of new registration points).
void
BM_CutMapRebuild(benchmark::State& state)
{
  mapper::LocalMap& map = filledMap(40);
  const mapper::MapperConfig c = config(static_cast<double>(state.range(0)));
  mapper::CutMap cut(c.map, c.map_index, c.fallback);
  cut.update(map, Eigen::Vector3d(50, 0, 0), true); // Gaussians computed once
  for (auto _ : state)
    cut.update(map, Eigen::Vector3d(50, 0, 0), true);
  state.counters["cut_points"] = static_cast<double>(cut.size());
}
BENCHMARK(BM_CutMapRebuild)->Arg(50)->Arg(100)->Arg(0)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
