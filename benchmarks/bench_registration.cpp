// bench_registration: median align time and error of PenaltyIterativeClosestPoint in
// each cost mode next to PCL's ICP, ICP with normals and GICP on the same downsampled
// clouds, in one run, on three real pairs: the outdoor lidar pair, bun0/bun4 and two
// consecutive KITTI-360 scans. Prints a table and writes CSV.
//
//   bench_registration [--repeats 5] [--csv bench_registration.csv] [--data DIR]
//                      [--threads N]   (PenaltyIterativeClosestPoint's thread count;
//                                       0: OpenMP's default)
//                      [--only TEXT]   (only the methods whose name contains TEXT, e.g.
//                                       to profile one; the GICP ratio then needs GICP)
#include <pcl_penalty_icp/app/malloc_policy.h>
#include <pcl_penalty_icp/app/omp_wait_policy.h>
#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/csv_table.h>
#include <pcl_penalty_icp/penalty_icp.h>

#include <pcl/common/io.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {
using PXYZ = pcl::PointXYZ;
int g_threads = 0;  ///< --threads
std::string g_only; ///< --only
using PN = pcl::PointNormal;
using Clock = std::chrono::steady_clock;

template <typename P>
typename pcl::PointCloud<P>::Ptr
voxel(const typename pcl::PointCloud<P>::Ptr& in, float leaf)
{
  auto out = pcl::make_shared<pcl::PointCloud<P>>();
  pcl::VoxelGrid<P> vg;
  vg.setInputCloud(in);
  vg.setLeafSize(leaf, leaf, leaf);
  vg.filter(*out);
  return out;
}

pcl::PointCloud<PN>::Ptr
withNormals(const pcl::PointCloud<PXYZ>::Ptr& in)
{
  pcl::NormalEstimationOMP<PXYZ, PN> ne;
  ne.setInputCloud(in);
  ne.setKSearch(20);
  auto out = pcl::make_shared<pcl::PointCloud<PN>>();
  ne.compute(*out);
  for (std::size_t i = 0; i < in->size(); ++i) {
    (*out)[i].x = (*in)[i].x;
    (*out)[i].y = (*in)[i].y;
    (*out)[i].z = (*in)[i].z;
  }
  return out;
}

struct Result
{
  std::string pair, method;
  double median_ms = 0, err_t = 0, err_r_deg = 0;
  bool converged = false;
  std::size_t src_points = 0, tgt_points = 0;
};

std::pair<double, double>
poseError(const Eigen::Matrix4f& A, const Eigen::Matrix4f& B)
{
  const Eigen::Matrix4d D = A.cast<double>().inverse() * B.cast<double>();
  return {D.topRightCorner<3, 1>().norm(),
          Eigen::AngleAxisd(Eigen::Matrix3d(D.topLeftCorner<3, 3>())).angle() * 180
              / M_PI};
}

// Runs `align` (which builds the method, sets the clouds — so per-target work such as
// covariances or normals is timed — aligns and returns T and converged) `repeats`
// times.
Result
measure(const std::string& pair,
        const std::string& method,
        int repeats,
        const Eigen::Matrix4f& T_ref,
        const std::function<std::pair<Eigen::Matrix4f, bool>()>& align)
{
  std::vector<double> ms;
  Result r;
  r.pair = pair;
  r.method = method;
  if (method.find(g_only) == std::string::npos) {
    r.median_ms = std::numeric_limits<double>::quiet_NaN(); // not run (--only)
    return r;
  }
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    const auto [T, ok] = align();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    const auto [et, er] = poseError(T, T_ref);
    r.err_t = et;
    r.err_r_deg = er;
    r.converged = ok;
  }
  std::sort(ms.begin(), ms.end());
  r.median_ms = ms[ms.size() / 2];
  return r;
}

Eigen::Matrix4f
perturb(const Eigen::Matrix4f& T, double yaw_deg, const Eigen::Vector3f& t)
{
  Eigen::Affine3f D
      = Eigen::Translation3f(t)
        * Eigen::AngleAxisf(yaw_deg * M_PI / 180, Eigen::Vector3f::UnitZ());
  return D.matrix() * T;
}

// Configures any pcl::Registration the same way and aligns once.
template <typename Reg, typename CloudPtr>
std::pair<Eigen::Matrix4f, bool>
alignWith(Reg& reg,
          const CloudPtr& src,
          const CloudPtr& tgt,
          double max_dist,
          const Eigen::Matrix4f& guess)
{
  reg.setMaxCorrespondenceDistance(max_dist);
  reg.setMaximumIterations(50);
  reg.setTransformationEpsilon(1e-8);
  reg.setInputSource(src);
  reg.setInputTarget(tgt);
  typename Reg::PointCloudSource out;
  reg.align(out, guess);
  return {reg.getFinalTransformation(), reg.hasConverged()};
}

void
runPair(const std::string& name,
        const pcl::PointCloud<PXYZ>::Ptr& src,
        const pcl::PointCloud<PXYZ>::Ptr& tgt,
        const Eigen::Matrix4f& T_ref,
        const Eigen::Matrix4f& guess,
        double max_dist,
        int repeats,
        std::vector<Result>& out)
{
  using pcl_penalty_icp::CostMode;
  const std::size_t first = out.size();
  for (auto [mode, label] :
       {std::pair{CostMode::PointToPlane, "penalty_icp plane"},
        std::pair{CostMode::PointToGaussian, "penalty_icp gaussian"},
        std::pair{CostMode::GaussianToGaussian, "penalty_icp g2g"}}) {
    out.push_back(measure(name, label, repeats, T_ref, [&, mode = mode] {
      pcl_penalty_icp::PenaltyIterativeClosestPoint<PXYZ, PXYZ> icp;
      pcl_penalty_icp::Parallelism par;
      par.threads = g_threads;
      icp.setParallelism(par);
      icp.setStopWhenObjectiveRises(true); // the guess is 0.37 m / 2 deg off
      icp.setCostMode(mode);
      return alignWith(icp, src, tgt, max_dist, guess);
    }));
  }
  out.push_back(measure(name, "pcl::IterativeClosestPoint", repeats, T_ref, [&] {
    pcl::IterativeClosestPoint<PXYZ, PXYZ> icp;
    return alignWith(icp, src, tgt, max_dist, guess);
  }));
  out.push_back(
      measure(name, "pcl::IterativeClosestPointWithNormals", repeats, T_ref, [&] {
        pcl::IterativeClosestPointWithNormals<PN, PN> icp; // normal estimation is timed
        return alignWith(icp, withNormals(src), withNormals(tgt), max_dist, guess);
      }));
  out.push_back(
      measure(name, "pcl::GeneralizedIterativeClosestPoint", repeats, T_ref, [&] {
        pcl::GeneralizedIterativeClosestPoint<PXYZ, PXYZ> icp;
        return alignWith(icp, src, tgt, max_dist, guess);
      }));
  for (std::size_t i = first; i < out.size(); ++i) {
    out[i].src_points = src->size();
    out[i].tgt_points = tgt->size();
  }
}

} // namespace

int
main(int argc, char** argv)
{
  pcl_penalty_icp::app::passiveOmpWaitByDefault(argv); // before any thread
  pcl_penalty_icp::app::keepFreedMemoryByDefault();
  int repeats = 5;
  std::string csv = "bench_registration.csv";
  std::string data = PPI_SHARED_DATA_DIR;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--repeats")
      repeats = std::max(1, std::atoi(argv[i + 1]));
    else if (a == "--csv")
      csv = argv[i + 1];
    else if (a == "--data")
      data = argv[i + 1];
    else if (a == "--threads")
      g_threads = std::max(0, std::atoi(argv[i + 1]));
    else if (a == "--only")
      g_only = argv[i + 1];
    else {
      std::fprintf(stderr,
                   "usage: %s [--repeats N] [--csv FILE] [--data DIR] [--threads N] "
                   "[--only TEXT]\n",
                   argv[0]);
      return 1;
    }
  }
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  const std::string reg = data + "/registration/";
  std::vector<Result> results;

  auto tgt_full = pcl::make_shared<pcl::PointCloud<PXYZ>>();
  auto src_full = pcl::make_shared<pcl::PointCloud<PXYZ>>();
  if (pcl::io::loadPCDFile(reg + "outdoor_251370668.pcd", *tgt_full) != 0
      || pcl::io::loadPCDFile(reg + "outdoor_251371071.pcd", *src_full) != 0) {
    std::fprintf(stderr,
                 "bench_registration: cannot read the outdoor pair in %s\n",
                 reg.c_str());
    return 1;
  }
  Eigen::Matrix4f T_ref;
  {
    std::ifstream in(reg + "outdoor_relative.txt");
    for (int i = 0; i < 16; ++i)
      in >> T_ref(i / 4, i % 4);
  }
  // Same downsampled clouds for every method.
  const auto src = voxel<PXYZ>(src_full, 0.25f), tgt = voxel<PXYZ>(tgt_full, 0.25f);
  runPair("outdoor",
          src,
          tgt,
          T_ref,
          perturb(T_ref, 2.0, {0.3, -0.2, 0.1}),
          1.0,
          repeats,
          results);

  auto bun0 = pcl::make_shared<pcl::PointCloud<PXYZ>>();
  auto bun4 = pcl::make_shared<pcl::PointCloud<PXYZ>>();
  if (pcl::io::loadPCDFile(reg + "bun0.pcd", *bun0) == 0
      && pcl::io::loadPCDFile(reg + "bun4.pcd", *bun4) == 0) {
    // No ground truth for bun0/bun4: the error column is against PCL ICP's result.
    pcl::IterativeClosestPoint<PXYZ, PXYZ> ref;
    ref.setMaxCorrespondenceDistance(0.05);
    ref.setMaximumIterations(50);
    ref.setTransformationEpsilon(1e-8);
    ref.setInputSource(bun0);
    ref.setInputTarget(bun4);
    pcl::PointCloud<PXYZ> o;
    ref.align(o);
    runPair("bunny",
            bun0,
            bun4,
            ref.getFinalTransformation(),
            Eigen::Matrix4f::Identity(),
            0.05,
            repeats,
            results);
  }

  // Two consecutive KITTI-360 scans (HDL-64E, ~0.5-1 m apart), downsampled as the
  // outdoor pair. The data has no poses: the reference is PCL GICP on 0.1 m voxels,
  // coarse to fine from identity (like outdoor_relative.txt, a GICP result).
  const std::string k360 = data + "/kitti360_0000_3000-3029/velodyne_points/data/";
  try {
    pcl::PointCloud<pcl::PointXYZI> a, b;
    pcl_penalty_icp::io::loadKittiBin(k360 + "0000003000.bin", a);
    pcl_penalty_icp::io::loadKittiBin(k360 + "0000003001.bin", b);
    auto tgt_k = pcl::make_shared<pcl::PointCloud<PXYZ>>();
    auto src_k = pcl::make_shared<pcl::PointCloud<PXYZ>>();
    pcl::copyPointCloud(a, *tgt_k);
    pcl::copyPointCloud(b, *src_k);
    Eigen::Matrix4f T_k = Eigen::Matrix4f::Identity();
    {
      const auto s01 = voxel<PXYZ>(src_k, 0.1f), t01 = voxel<PXYZ>(tgt_k, 0.1f);
      for (double dist : {3.0, 1.0, 0.5}) {
        pcl::GeneralizedIterativeClosestPoint<PXYZ, PXYZ> ref;
        ref.setMaxCorrespondenceDistance(dist);
        ref.setMaximumIterations(50);
        ref.setTransformationEpsilon(1e-10);
        ref.setInputSource(s01);
        ref.setInputTarget(t01);
        pcl::PointCloud<PXYZ> o;
        ref.align(o, T_k);
        T_k = ref.getFinalTransformation();
      }
    }
    runPair("kitti360",
            voxel<PXYZ>(src_k, 0.25f),
            voxel<PXYZ>(tgt_k, 0.25f),
            T_k,
            perturb(T_k, 2.0, {0.3, -0.2, 0.1}),
            1.0,
            repeats,
            results);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_registration: no KITTI-360 pair (%s)\n", e.what());
  }

  double gicp_ms = 0;
  for (const auto& r : results)
    if (r.pair == "outdoor" && r.method == "pcl::GeneralizedIterativeClosestPoint")
      gicp_ms = r.median_ms;
  std::printf("%-9s %-40s %8s %8s %10s %10s %9s %12s\n",
              "pair",
              "method",
              "src",
              "tgt",
              "median_ms",
              "err_m",
              "err_deg",
              "x_vs_GICP");
  pcl_penalty_icp::io::CsvTable s({"pair",
                                   "method",
                                   "src_points",
                                   "tgt_points",
                                   "repeats",
                                   "median_ms",
                                   "err_m",
                                   "err_deg",
                                   "converged",
                                   "speedup_vs_gicp"});
  results.erase(std::remove_if(results.begin(),
                               results.end(),
                               [](const Result& r) { return std::isnan(r.median_ms); }),
                results.end());
  for (const auto& r : results) {
    double g = gicp_ms;
    for (const auto& q : results)
      if (q.pair == r.pair && q.method == "pcl::GeneralizedIterativeClosestPoint")
        g = q.median_ms;
    const double speedup = g / r.median_ms;
    std::printf("%-9s %-40s %8zu %8zu %10.1f %10.4f %9.3f %12.2f%s\n",
                r.pair.c_str(),
                r.method.c_str(),
                r.src_points,
                r.tgt_points,
                r.median_ms,
                r.err_t,
                r.err_r_deg,
                speedup,
                r.converged ? "" : "  (not converged)");
    s.row() << r.pair << r.method << r.src_points << r.tgt_points << repeats
            << r.median_ms << r.err_t << r.err_r_deg << r.converged << speedup;
  }
  std::printf("(error: outdoor vs outdoor_relative.txt, a GICP reference; bunny vs "
              "pcl::IterativeClosestPoint; kitti360 3001->3000 vs PCL GICP on 0.1 m "
              "voxels; threads %d)\n",
              g_threads);
  s.save(csv);
  std::printf("wrote %s\n", csv.c_str());
  return 0;
}
