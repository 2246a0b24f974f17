#include <pcl_penalty_icp/eval/map_metrics.h>
#include <pcl_penalty_icp/io/cloud_io.h>
// Header only (no link to the registration library): carries exceptions out of the
// parallel regions.
#include <pcl_penalty_icp/omp_exception.h>

#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>
#include <pcl/io/ply_io.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace pcl_penalty_icp {
namespace eval {
namespace {

/// The indices evaluated: every finite point, or max_samples of them with a stride.
std::vector<int>
sampleIndices(const pcl::PointCloud<pcl::PointXYZ>& map, std::size_t max_samples)
{
  std::vector<int> finite;
  finite.reserve(map.size());
  for (std::size_t i = 0; i < map.size(); ++i)
    if (pcl::isFinite(map[i]))
      finite.push_back(static_cast<int>(i));
  if (max_samples == 0 || finite.size() <= max_samples)
    return finite;
  std::vector<int> out;
  out.reserve(max_samples);
  const double stride = static_cast<double>(finite.size()) / max_samples;
  for (std::size_t k = 0; k < max_samples; ++k)
    out.push_back(finite[static_cast<std::size_t>(k * stride)]);
  return out;
}

/// Tree over the finite points of `map`; indices refer to `map`.
struct FiniteTree
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;

  explicit FiniteTree(const pcl::PointCloud<pcl::PointXYZ>& map)
  : cloud(new pcl::PointCloud<pcl::PointXYZ>)
  {
    pcl::copyPointCloud(map, *cloud);
    // KdTreeFLANN skips non-finite points itself when the cloud is not dense.
    cloud->is_dense = false;
    tree.setInputCloud(cloud);
  }
};

/// Covariance of the radius neighbourhood of map[idx]; false when too small.
bool
neighbourhoodCovariance(const pcl::PointCloud<pcl::PointXYZ>& map,
                        const pcl::KdTreeFLANN<pcl::PointXYZ>& tree,
                        int idx,
                        double radius,
                        pcl::Indices& nn,
                        std::vector<float>& d2,
                        Eigen::Matrix3d& cov)
{
  if (tree.radiusSearch(map[idx], radius, nn, d2) < kMinNeighbourhood)
    return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto j : nn)
    mean += map[j].getVector3fMap().cast<double>();
  mean /= static_cast<double>(nn.size());
  cov.setZero();
  for (const auto j : nn) {
    const Eigen::Vector3d e = map[j].getVector3fMap().cast<double>() - mean;
    cov.noalias() += e * e.transpose();
  }
  cov /= static_cast<double>(nn.size());
  return cov.allFinite();
}

} // namespace

double
meanMapEntropy(const pcl::PointCloud<pcl::PointXYZ>& map,
               double radius,
               std::size_t max_samples)
{
  const std::vector<int> samples = sampleIndices(map, max_samples);
  if (samples.empty() || !(radius > 0.0))
    return std::numeric_limits<double>::quiet_NaN();
  const FiniteTree ft(map);
  const double two_pi_e = 2.0 * M_PI * std::exp(1.0);
  double sum = 0.0;
  long long used = 0;
  const auto n = static_cast<std::ptrdiff_t>(samples.size());
  OmpExceptionGuard guard;
#pragma omp parallel reduction(+ : sum, used)
  {
    pcl::Indices nn;
    std::vector<float> d2;
    Eigen::Matrix3d cov;
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      guard.run([&] {
        if (!neighbourhoodCovariance(
                *ft.cloud, ft.tree, samples[k], radius, nn, d2, cov))
          return;
        const double det = (two_pi_e * cov).determinant();
        if (!(det > 0.0) || !std::isfinite(det))
          return;
        sum += 0.5 * std::log(det);
        ++used;
      });
    }
  }
  guard.rethrow();
  return used == 0 ? std::numeric_limits<double>::quiet_NaN()
                   : sum / static_cast<double>(used);
}

PlaneThicknessStats
planeThickness(const pcl::PointCloud<pcl::PointXYZ>& map,
               double radius,
               std::size_t max_samples,
               const PlanarityParams& planarity)
{
  PlaneThicknessStats s;
  s.mean_thickness = s.median_thickness = std::numeric_limits<double>::quiet_NaN();
  const std::vector<int> samples = sampleIndices(map, max_samples);
  if (samples.empty() || !(radius > 0.0))
    return s;
  const FiniteTree ft(map);
  const auto n = static_cast<std::ptrdiff_t>(samples.size());
  // NaN: no neighbourhood; -1: not planar; otherwise sqrt(l1).
  std::vector<double> thickness(samples.size(),
                                std::numeric_limits<double>::quiet_NaN());
  OmpExceptionGuard guard;
#pragma omp parallel
  {
    pcl::Indices nn;
    std::vector<float> d2;
    Eigen::Matrix3d cov;
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      guard.run([&] {
        if (!neighbourhoodCovariance(
                *ft.cloud, ft.tree, samples[k], radius, nn, d2, cov))
          return;
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov, Eigen::EigenvaluesOnly);
        const Eigen::Vector3d l = es.eigenvalues().cwiseMax(0.0); // ascending
        const bool planar = l(2) > 0.0 && l(1) >= planarity.min_l2_over_l3 * l(2)
                            && l(0) <= planarity.max_l1_over_l2 * l(1);
        thickness[k] = planar ? std::sqrt(l(0)) : -1.0;
      });
    }
  }
  guard.rethrow();
  std::vector<double> planar;
  planar.reserve(thickness.size());
  for (const double t : thickness) {
    if (std::isnan(t))
      continue;
    ++s.evaluated;
    if (t >= 0.0)
      planar.push_back(t);
  }
  s.planar = planar.size();
  if (planar.empty())
    return s;
  double sum = 0.0;
  for (const double t : planar)
    sum += t;
  s.mean_thickness = sum / static_cast<double>(planar.size());
  auto mid = planar.begin() + planar.size() / 2;
  std::nth_element(planar.begin(), mid, planar.end());
  s.median_thickness = *mid;
  return s;
}

double
meanPlaneThickness(const pcl::PointCloud<pcl::PointXYZ>& map,
                   double radius,
                   std::size_t max_samples)
{
  return planeThickness(map, radius, max_samples, PlanarityParams{}).mean_thickness;
}

SurfaceDistanceStats
surfaceDistance(
    const pcl::PointCloud<pcl::PointXYZ>& map,
    const std::function<double(const Eigen::Vector3d&)>& distance_to_true_surface,
    std::size_t max_samples)
{
  SurfaceDistanceStats s;
  const std::vector<int> samples = sampleIndices(map, max_samples);
  if (samples.empty() || !distance_to_true_surface)
    return s;
  std::vector<double> d(samples.size());
  const auto n = static_cast<std::ptrdiff_t>(samples.size());
  OmpExceptionGuard guard;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t k = 0; k < n; ++k)
    guard.run([&] {
      d[k] = std::abs(
          distance_to_true_surface(map[samples[k]].getVector3fMap().cast<double>()));
    });
  guard.rethrow();
  s.count = d.size();
  double sum = 0.0, sum2 = 0.0;
  std::size_t in5 = 0, in10 = 0;
  for (const double v : d) {
    sum += v;
    sum2 += v * v;
    s.max = std::max(s.max, v);
    in5 += v < 0.05;
    in10 += v < 0.10;
  }
  const double cnt = static_cast<double>(s.count);
  s.mean = sum / cnt;
  s.rmse = std::sqrt(sum2 / cnt);
  s.within_5cm = in5 / cnt;
  s.within_10cm = in10 / cnt;
  std::sort(d.begin(), d.end());
  s.median = d[d.size() / 2];
  s.p95 = d[std::min(d.size() - 1, static_cast<std::size_t>(0.95 * cnt))];
  return s;
}

namespace {

/// The map's points as the file holds them: .pcd through the checked reader (a
/// malformed map is refused naming it, never read by PCL), .ply through PCL's.
void
readMapFile(const std::string& path, pcl::PointCloud<pcl::PointXYZ>& all)
{
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  if (ext == ".pcd") {
    io::loadCloudPcd(path, all);
    return;
  }
  if (ext != ".ply")
    throw std::runtime_error("loadMapCloud: " + path + ": not a .pcd or .ply file");
  pcl::PCLPointCloud2 blob;
  if (pcl::io::loadPLYFile(path, blob) < 0)
    throw std::runtime_error("loadMapCloud: cannot read " + path);
  const auto has = [&](const char* f) {
    return std::any_of(blob.fields.begin(),
                       blob.fields.end(),
                       [&](const pcl::PCLPointField& x) { return x.name == f; });
  };
  if (!has("x") || !has("y") || !has("z"))
    throw std::runtime_error("loadMapCloud: " + path + " has no x/y/z fields");
  pcl::fromPCLPointCloud2(blob, all);
}

} // namespace

pcl::PointCloud<pcl::PointXYZ>::Ptr
loadMapCloud(const std::string& path)
{
  pcl::PointCloud<pcl::PointXYZ> all;
  readMapFile(path, all);
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  out->reserve(all.size());
  for (const auto& p : all)
    if (pcl::isFinite(p))
      out->push_back(p);
  out->is_dense = true;
  return out;
}

} // namespace eval
} // namespace pcl_penalty_icp
