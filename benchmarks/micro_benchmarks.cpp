// micro_benchmarks: Google Benchmark timings of the registration library's hot paths on
// the outdoor pair of ../shared/data/registration (voxel-downsampled like
// bench_registration): per-point Gaussians, correspondence search (OpenMP vs PCL's
// serial CorrespondenceEstimation) and the normal-equation accumulation of one
// point-to-Gaussian step in each cost mode.
//
//   micro_benchmarks [--benchmark_filter=REGEX] [--benchmark_min_time=0.2]
#include <pcl_penalty_icp/correspondence_estimation_omp.h>
#include <pcl_penalty_icp/target_gaussians.h>
#include <pcl_penalty_icp/transformation_estimation_point_to_gaussian.h>

#include <pcl/common/transforms.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/registration/correspondence_estimation.h>

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include <fstream>
#include <stdexcept>
#include <string>

namespace {

using P = pcl::PointXYZ;
using Cloud = pcl::PointCloud<P>;

/// The outdoor pair, loaded and downsampled once.
struct OutdoorPair
{
  Cloud::Ptr source, target; // voxel 0.25 m (registration input)
  Cloud::Ptr source_moved;   // source in the target frame (reference pose)
  bool ok = false;

  static const OutdoorPair&
  get()
  {
    static const OutdoorPair pair = load();
    return pair;
  }

private:
  static Cloud::Ptr
  voxel(const Cloud::Ptr& in, float leaf)
  {
    auto out = pcl::make_shared<Cloud>();
    pcl::VoxelGrid<P> vg;
    vg.setInputCloud(in);
    vg.setLeafSize(leaf, leaf, leaf);
    vg.filter(*out);
    return out;
  }

  static OutdoorPair
  load()
  {
    OutdoorPair p;
    const std::string dir = std::string(PPI_SHARED_DATA_DIR) + "/registration/";
    auto tgt = pcl::make_shared<Cloud>(), src = pcl::make_shared<Cloud>();
    if (pcl::io::loadPCDFile(dir + "outdoor_251370668.pcd", *tgt) != 0
        || pcl::io::loadPCDFile(dir + "outdoor_251371071.pcd", *src) != 0)
      return p;
    Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
    std::ifstream in(dir + "outdoor_relative.txt");
    for (int i = 0; i < 16; ++i)
      in >> T(i / 4, i % 4);
    p.source = voxel(src, 0.25f);
    p.target = voxel(tgt, 0.25f);
    p.source_moved = pcl::make_shared<Cloud>();
    pcl::transformPointCloud(*p.source, *p.source_moved, T);
    p.ok = true;
    return p;
  }
};

#define PPI_REQUIRE_DATA(state)                                                        \
  const OutdoorPair& data = OutdoorPair::get();                                        \
  if (!data.ok) {                                                                      \
    state.SkipWithError("outdoor pair not found in " PPI_SHARED_DATA_DIR);             \
    return;                                                                            \
  }

// Gaussians of every target point (the per-target work of
// PenaltyIterativeClosestPoint), k nearest neighbours, tree prebuilt.
void
BM_ComputePointGaussians(benchmark::State& state)
{
  PPI_REQUIRE_DATA(state)
  pcl::KdTreeFLANN<P> tree;
  tree.setInputCloud(data.target);
  pcl_penalty_icp::GaussianEstimationParams params;
  params.k_neighbours = static_cast<int>(state.range(0));
  pcl_penalty_icp::PointGaussians out;
  for (auto _ : state) {
    pcl_penalty_icp::computePointGaussians(*data.target, tree, params, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * data.target->size());
  state.counters["points"] = static_cast<double>(data.target->size());
}
BENCHMARK(BM_ComputePointGaussians)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

// KdTreeFLANN build of the target (what a cut-map rebuild pays per point).
void
BM_KdTreeBuild(benchmark::State& state)
{
  PPI_REQUIRE_DATA(state)
  for (auto _ : state) {
    pcl::KdTreeFLANN<P> tree;
    tree.setInputCloud(data.target);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * data.target->size());
}
BENCHMARK(BM_KdTreeBuild)->Unit(benchmark::kMillisecond);

// One nearest-neighbour correspondence pass of the whole source (tree built outside).
template <typename Estimation>
void
correspondences(benchmark::State& state)
{
  PPI_REQUIRE_DATA(state)
  Estimation est;
  est.setInputSource(data.source_moved);
  est.setInputTarget(data.target);
  pcl::Correspondences c;
  est.determineCorrespondences(c, 1.0); // builds the target tree once
  for (auto _ : state) {
    est.determineCorrespondences(c, 1.0);
    benchmark::DoNotOptimize(c.data());
  }
  state.SetItemsProcessed(state.iterations() * data.source_moved->size());
  state.counters["matched"] = static_cast<double>(c.size());
}
void
BM_Correspondences_PCL(benchmark::State& state)
{
  correspondences<pcl::registration::CorrespondenceEstimation<P, P>>(state);
}
void
BM_Correspondences_OMP(benchmark::State& state)
{
  correspondences<pcl_penalty_icp::CorrespondenceEstimationOMP<P, P>>(state);
}
BENCHMARK(BM_Correspondences_PCL)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Correspondences_OMP)->Unit(benchmark::kMillisecond)->UseRealTime();

// Accumulating and solving the 6x6 normal equations of one step for the source's
// correspondences
// (TransformationEstimationPointToGaussian::estimateRigidTransformation).
void
BM_NormalEquations(benchmark::State& state)
{
  PPI_REQUIRE_DATA(state)
  using Est = pcl_penalty_icp::TransformationEstimationPointToGaussian<P, P>;
  const auto mode = static_cast<pcl_penalty_icp::CostMode>(state.range(0));
  pcl_penalty_icp::CorrespondenceEstimationOMP<P, P> ce;
  ce.setInputSource(data.source_moved);
  ce.setInputTarget(data.target);
  pcl::Correspondences c;
  ce.determineCorrespondences(c, 1.0);
  auto gaussians = pcl::make_shared<pcl_penalty_icp::PointGaussians>();
  pcl_penalty_icp::computePointGaussians<P>(data.target, {}, *gaussians);
  Est est;
  est.setCostMode(mode);
  est.setTargetGaussians(gaussians);
  Est::Matrix4 T;
  for (auto _ : state) {
    est.estimateRigidTransformation(*data.source_moved, *data.target, c, T);
    benchmark::DoNotOptimize(T.data());
  }
  state.SetItemsProcessed(state.iterations() * c.size());
  state.counters["correspondences"] = static_cast<double>(c.size());
  state.SetLabel(mode == pcl_penalty_icp::CostMode::PointToPlane ? "point-to-plane"
                 : mode == pcl_penalty_icp::CostMode::PointToGaussian
                     ? "point-to-gaussian"
                     : "gaussian-to-gaussian");
}
BENCHMARK(BM_NormalEquations)
    ->Arg(static_cast<int>(pcl_penalty_icp::CostMode::PointToPlane))
    ->Arg(static_cast<int>(pcl_penalty_icp::CostMode::PointToGaussian))
    ->Arg(static_cast<int>(pcl_penalty_icp::CostMode::GaussianToGaussian))
    ->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
