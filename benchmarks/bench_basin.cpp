// bench_basin: the robustness basin of each registration method. From initial guesses
// offset from the reference pose on a grid of translation x rotation magnitudes (each
// cell: --trials random directions, the same for every method), the success rate of
// PenaltyIterativeClosestPoint (point-to-plane, point-to-Gaussian, Gaussian-to-
// Gaussian) next to pcl::IterativeClosestPoint, IterativeClosestPointWithNormals,
// GeneralizedIterativeClosestPoint and NormalDistributionsTransform, on the outdoor
// pair of ../shared/data/registration and on simulated forest scan pairs (trunks and
// branches are not planes: where point-to-plane and point-to-Gaussian differ most).
// Success: final error below --max-error-m and --max-error-deg of the reference.
// Open3D's ICP/GICP would be peers when Debian's libopen3d-dev is installed; this
// build has no Open3D support and says so.
//
//   bench_basin [--translations 0,0.5,1,2] [--rotations 0,5,10,20] [--trials 3]
//               [--forest-pairs 1] [--methods all|name,...] [--csv bench_basin.csv]
//               [--max-error-m 0.15] [--max-error-deg 1.0] [--data DIR] [--no-outdoor]
#include "basin_methods.h"

#include <pcl_penalty_icp/io/csv_table.h>
#include <pcl_penalty_icp/sim/lidar.h>
#include <pcl_penalty_icp/sim/simulation.h>

#include <pcl/common/transforms.h>
#include <pcl/console/print.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace bench_basin;
namespace ppi = pcl_penalty_icp;

std::vector<std::string>
split(const std::string& s)
{
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty())
      out.push_back(item);
  return out;
}

Cloud::Ptr
voxel(const Cloud::Ptr& in, float leaf)
{
  auto out = pcl::make_shared<Cloud>();
  pcl::VoxelGrid<P> vg;
  vg.setInputCloud(in);
  vg.setLeafSize(leaf, leaf, leaf);
  vg.filter(*out);
  return out;
}

/// Keeps points at range in [min_r, max_r] of the scan origin (drops the platform).
Cloud::Ptr
rangeCrop(const pcl::PointCloud<pcl::PointXYZI>& in, float min_r, float max_r)
{
  auto out = pcl::make_shared<Cloud>();
  for (const auto& p : in) {
    const float r = p.getVector3fMap().norm();
    if (std::isfinite(r) && r >= min_r && r <= max_r)
      out->push_back(P(p.x, p.y, p.z));
  }
  return out;
}

struct Cell
{
  std::string dataset, method;
  double translation = 0, rotation = 0;
  int trials = 0, successes = 0;
  double median_ms = 0, mean_error_m = 0;
};

std::vector<Pair>
forestPairs(int count)
{
  std::vector<Pair> out;
  if (count <= 0)
    return out;
  const ppi::sim::Simulation sim(ppi::sim::presetConfig("forest"));
  const std::size_t n = sim.numScans();
  for (int k = 0; k < count; ++k) {
    // Scans 1 s apart (10 at 10 Hz) in the middle part of the run: dense forest.
    const std::size_t i = n * (30 + 15 * k) / 100, j = std::min(n - 1, i + 10);
    const auto si = sim.scan(i), sj = sim.scan(j);
    const Eigen::Isometry3d Ti = sim.T_map_scan(sim.scanStamp(i));
    const Eigen::Isometry3d Tj = sim.T_map_scan(sim.scanStamp(j));
    Pair p;
    p.name = "forest_sim_" + std::to_string(i);
    p.target = voxel(rangeCrop(si.cloud, 1.5f, 100.0f), 0.25f);
    p.source = voxel(rangeCrop(sj.cloud, 1.5f, 100.0f), 0.25f);
    p.T_ref = (Ti.inverse() * Tj).matrix().cast<float>();
    out.push_back(p);
  }
  return out;
}

} // namespace

int
main(int argc, char** argv)
{
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_basin: %s needs a value\n", a.c_str());
        std::exit(1);
      }
      return argv[++i];
    };
    const auto numbers = [&] {
      std::vector<double> v;
      for (const auto& s : split(value()))
        v.push_back(std::atof(s.c_str()));
      return v;
    };
    if (a == "--translations")
      opt.translations = numbers();
    else if (a == "--rotations")
      opt.rotations = numbers();
    else if (a == "--trials")
      opt.trials = std::max(1, std::atoi(value().c_str()));
    else if (a == "--forest-pairs")
      opt.forest_pairs = std::atoi(value().c_str());
    else if (a == "--methods") {
      const std::string v = value();
      opt.methods = v == "all" ? std::vector<std::string>{} : split(v);
    } else if (a == "--csv")
      opt.csv = value();
    else if (a == "--data")
      opt.data = value();
    else if (a == "--max-error-m")
      opt.max_error_m = std::atof(value().c_str());
    else if (a == "--max-error-deg")
      opt.max_error_deg = std::atof(value().c_str());
    else if (a == "--no-outdoor")
      opt.outdoor = false;
    else {
      std::fprintf(
          stderr,
          "usage: %s [--translations a,b,..] [--rotations a,b,..] [--trials N] "
          "[--forest-pairs N] [--methods all|names] [--csv FILE] "
          "[--max-error-m X] [--max-error-deg X] [--data DIR] [--no-outdoor]\n",
          argv[0]);
      return 1;
    }
  }
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  std::printf("Open3D peers: skipped (this build has no Open3D; Debian's libopen3d-dev "
              "is not installed)\n");

  std::vector<Pair> pairs;
  if (opt.outdoor) {
    const std::string reg = opt.data + "/registration/";
    auto tgt = pcl::make_shared<Cloud>(), src = pcl::make_shared<Cloud>();
    if (pcl::io::loadPCDFile(reg + "outdoor_251370668.pcd", *tgt) != 0
        || pcl::io::loadPCDFile(reg + "outdoor_251371071.pcd", *src) != 0) {
      std::fprintf(
          stderr, "bench_basin: cannot read the outdoor pair in %s\n", reg.c_str());
      return 1;
    }
    Pair p;
    p.name = "outdoor";
    std::ifstream in(reg + "outdoor_relative.txt");
    for (int i = 0; i < 16; ++i)
      in >> p.T_ref(i / 4, i % 4);
    p.source = voxel(src, 0.25f);
    p.target = voxel(tgt, 0.25f);
    pairs.push_back(p);
  }
  for (auto& p : forestPairs(opt.forest_pairs))
    pairs.push_back(p);

  std::vector<Cell> cells;
  for (const auto& pair : pairs) {
    std::printf("[%s] source %zu, target %zu points\n",
                pair.name.c_str(),
                pair.source->size(),
                pair.target->size());
    std::fflush(stdout);
    auto methods = makeMethods(pair, opt);
    // The same random directions for every method.
    std::mt19937 rng(42);
    std::normal_distribution<double> g(0.0, 1.0);
    for (const double t : opt.translations)
      for (const double r : opt.rotations) {
        std::vector<Eigen::Matrix4f> guesses;
        for (int k = 0; k < opt.trials; ++k) {
          Eigen::Vector3d dir(g(rng), g(rng), 0.3 * g(rng));
          Eigen::Vector3d axis(0.3 * g(rng), 0.3 * g(rng), g(rng)); // mostly yaw
          Eigen::Affine3d D = Eigen::Translation3d(t * dir.normalized())
                              * Eigen::AngleAxisd(r * M_PI / 180.0, axis.normalized());
          guesses.push_back(D.matrix().cast<float>() * pair.T_ref);
        }
        for (auto& [name, align] : methods) {
          Cell c;
          c.dataset = pair.name;
          c.method = name;
          c.translation = t;
          c.rotation = r;
          std::vector<double> ms;
          double err_sum = 0;
          for (const auto& guess : guesses) {
            const auto t0 = std::chrono::steady_clock::now();
            const Eigen::Matrix4f T = align(guess);
            ms.push_back(std::chrono::duration<double, std::milli>(
                             std::chrono::steady_clock::now() - t0)
                             .count());
            const Eigen::Matrix4d E
                = pair.T_ref.cast<double>().inverse() * T.cast<double>();
            const double et = E.topRightCorner<3, 1>().norm();
            const double er
                = Eigen::AngleAxisd(Eigen::Matrix3d(E.topLeftCorner<3, 3>())).angle()
                  * 180 / M_PI;
            err_sum += et;
            ++c.trials;
            c.successes
                += T.allFinite() && et < opt.max_error_m && er < opt.max_error_deg;
          }
          std::sort(ms.begin(), ms.end());
          c.median_ms = ms[ms.size() / 2];
          c.mean_error_m = err_sum / c.trials;
          cells.push_back(c);
        }
      }
  }

  // Table: per dataset and method, success over the grid (rows: translation).
  ppi::io::CsvTable csv({"dataset",
                         "method",
                         "translation_m",
                         "rotation_deg",
                         "trials",
                         "successes",
                         "success_rate",
                         "median_ms",
                         "mean_error_m",
                         "max_error_m",
                         "max_error_deg"});
  for (const auto& c : cells)
    csv.row() << c.dataset << c.method << c.translation << c.rotation << c.trials
              << c.successes << double(c.successes) / c.trials << c.median_ms
              << c.mean_error_m << opt.max_error_m << opt.max_error_deg;
  std::printf(
      "\nsuccess rate (%%) over the basin grid, success = error < %.2f m and %.1f "
      "deg; rows translation offset (m), columns rotation offset (deg)\n",
      opt.max_error_m,
      opt.max_error_deg);
  std::set<std::string> printed;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    const std::string key = c.dataset + " / " + c.method;
    if (!printed.insert(key).second)
      continue;
    int succ = 0, tot = 0;
    double ms = 0;
    for (const auto& q : cells)
      if (q.dataset == c.dataset && q.method == c.method) {
        succ += q.successes;
        tot += q.trials;
        ms += q.median_ms;
      }
    std::printf("%-16s %-40s overall %5.1f%%  (%d/%d)\n",
                c.dataset.c_str(),
                c.method.c_str(),
                100.0 * succ / tot,
                succ,
                tot);
    std::printf("   t\\r  ");
    for (double r : opt.rotations)
      std::printf("%6g", r);
    std::printf("\n");
    for (double t : opt.translations) {
      std::printf("  %5g ", t);
      for (double r : opt.rotations)
        for (const auto& q : cells)
          if (q.dataset == c.dataset && q.method == c.method && q.translation == t
              && q.rotation == r)
            std::printf("%6.0f", 100.0 * q.successes / q.trials);
      std::printf("\n");
    }
  }
  csv.save(opt.csv);
  std::printf("wrote %s\n", opt.csv.c_str());
  return 0;
}
