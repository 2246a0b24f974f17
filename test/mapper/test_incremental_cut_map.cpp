// IncrementalCutMap: the loaded tiles follow the sensor, slots hold exactly the
// registration points of the loaded tiles, and the Gaussians computed at insertion
// match ones computed from scratch over the whole map.
#include <pcl_penalty_icp/mapper/incremental_cut_map.h>

#include <pcl/common/centroid.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

namespace mp = pcl_penalty_icp::mapper;
namespace ppi = pcl_penalty_icp;

namespace {

mp::MapperConfig
smallConfig()
{
  mp::MapperConfig c;
  c.map.r_max = 30.0;
  c.map.tile_size = 10.0;
  c.map.target_leaf = 0.3;
  c.map.gaussian_k = 12;
  c.map.gaussian_radius = 1.0;
  return c;
}

ppi::GaussianEstimationParams
paramsOf(const mp::MapperConfig& c)
{
  ppi::GaussianEstimationParams p;
  p.k_neighbours = c.map.gaussian_k;
  p.radius = c.map.gaussian_radius;
  p.min_neighbours = c.map.gaussian_min_neighbours;
  return p;
}

// A gently tilted plane sampled on the target voxels' centres over [x0, x1) x [y0, y1).
pcl::PointCloud<pcl::PointXYZ>
patch(float x0, float x1, float y0, float y1, float step = 0.3f)
{
  pcl::PointCloud<pcl::PointXYZ> out;
  for (float x = x0 + 0.15f; x < x1; x += step)
    for (float y = y0 + 0.15f; y < y1; y += step)
      out.push_back(pcl::PointXYZ(x, y, 0.02f * x + 0.15f));
  return out;
}

// The Gaussian of target `ref` from its k nearest map targets within the radius.
ppi::PointGaussian
fromScratch(const mp::LocalMap& map, mp::TargetRef ref, const mp::MapperConfig& c)
{
  const Eigen::Vector3f p = map.targetPosition(ref);
  std::vector<std::pair<float, mp::TargetRef>> all;
  for (mp::TargetRef t = 0; t < map.targetSize(); ++t) {
    const float d = (map.targetPosition(t) - p).squaredNorm();
    if (d <= c.map.gaussian_radius * c.map.gaussian_radius)
      all.emplace_back(d, t);
  }
  std::sort(all.begin(), all.end());
  if (all.size() > static_cast<std::size_t>(c.map.gaussian_k))
    all.resize(c.map.gaussian_k);
  if (all.size() < static_cast<std::size_t>(c.map.gaussian_min_neighbours))
    return ppi::PointGaussian();
  pcl::PointCloud<pcl::PointXYZ> nb;
  for (const auto& [d, t] : all)
    nb.push_back(pcl::PointXYZ(map.targetPosition(t).x(),
                               map.targetPosition(t).y(),
                               map.targetPosition(t).z()));
  Eigen::Matrix3d cov;
  Eigen::Vector4d mean;
  pcl::computeMeanAndCovarianceMatrix(nb, cov, mean);
  return ppi::gaussianFromCovariance(cov, paramsOf(c));
}

// A map and its incremental cut map that publishes every insertion at once.
struct PublishingAtOnce
{
  mp::MapperConfig c = [] {
    mp::MapperConfig config = smallConfig();
    config.map_index.rebuild_max_scans = 1;
    return config;
  }();
  mp::LocalMap map{c.map, c.parallelism};
  mp::IncrementalCutMap cut{
      c.map, c.map_index, c.icp, c.fallback, c.parallelism, paramsOf(c)};
};

// Every live slot is filed in the grid at its point; free slots hold no Gaussian.
std::size_t
checkSlots(const mp::IncrementalCutMap& cut)
{
  std::size_t live = 0;
  std::map<mp::TargetRef, int> seen;
  for (std::size_t s = 0; s < cut.cloud()->size(); ++s) {
    const Eigen::Vector3f p = (*cut.cloud())[s].getVector3fMap();
    if (!p.allFinite()) {
      EXPECT_FALSE((*cut.gaussians())[s].valid);
      continue;
    }
    ++live;
    // the slot's point is a map target (the grid finds it at distance 0)
    std::size_t nn;
    float d2;
    cut.search()->knnSearchWithin(p, 1, 0.01f, &nn, &d2);
    EXPECT_EQ(nn, s);
  }
  EXPECT_EQ(live, cut.size());
  return live;
}

// A sensor driven along x from 0 to `end` in `step`s, each scan a patch of the strip
// |y| < 3 reaching `reach` ahead of and behind it.
void
driveAlongX(
    mp::LocalMap& map, mp::IncrementalCutMap& cut, double end, double step, float reach)
{
  for (double x = 0.0; x <= end; x += step) {
    const Eigen::Vector3d sensor(x, 0, 0);
    cut.follow(map, sensor);
    map.insert(patch(float(x) - reach, float(x) + reach, -3.f, 3.f));
    cut.addInserted(map, sensor);
  }
}

TEST(IncrementalCutMap, GaussiansAtInsertionMatchFromScratch)
{
  const mp::MapperConfig c = smallConfig();
  mp::LocalMap map(c.map, c.parallelism);
  mp::IncrementalCutMap cut(
      c.map, c.map_index, c.icp, c.fallback, c.parallelism, paramsOf(c));
  const Eigen::Vector3d sensor(0, 0, 0);
  cut.follow(map, sensor);
  map.insert(patch(-8.f, 8.f, -8.f, 8.f));
  cut.addInserted(map, sensor);
  ASSERT_EQ(cut.size(), map.targetSize());
  checkSlots(cut);
  std::size_t compared = 0;
  for (std::size_t s = 0; s < cut.cloud()->size(); ++s) {
    const ppi::PointGaussian& g = (*cut.gaussians())[s];
    ASSERT_TRUE(g.valid);
    // the plane's normal
    EXPECT_GT(
        std::abs(g.eigenvectors.col(0).dot(Eigen::Vector3f(-0.02f, 0, 1).normalized())),
        0.999f);
    compared += 1;
  }
  // Against a Gaussian from scratch: same neighbourhood, same covariance (up to the
  // 16-bit storage of the eigenvectors).
  for (mp::TargetRef t = 0; t < map.targetSize(); t += 37) {
    const ppi::PointGaussian want = fromScratch(map, t, c);
    const ppi::PointGaussian got = map.target(t).gaussian();
    ASSERT_TRUE(want.valid && got.valid);
    EXPECT_LT((got.covariance() - want.covariance()).norm(),
              1e-3 * want.covariance().norm() + 1e-6);
  }
  EXPECT_GT(compared, 2000u);
}

TEST(IncrementalCutMap, SparseGaussiansAreRecomputedWhenTheirNeighbourhoodFills)
{
  PublishingAtOnce f;
  const mp::MapperConfig& c = f.c;
  mp::LocalMap& map = f.map;
  mp::IncrementalCutMap& cut = f.cut;
  const Eigen::Vector3d sensor(0, 0, 0);
  cut.follow(map, sensor);
  // Every second row first: 6-11 neighbours within 1 m, not final (k = 12).
  map.insert(patch(-4.f, 4.f, -4.f, 4.f, 0.6f));
  cut.addInserted(map, sensor);
  std::size_t not_final = 0;
  for (mp::TargetRef t = 0; t < map.targetSize(); ++t)
    not_final += !map.target(t).final();
  EXPECT_GT(not_final, map.targetSize() / 2);
  // Then the rest: each old Gaussian gains at least a quarter of its neighbours and is
  // recomputed, from the full neighbourhood now.
  map.insert(patch(-4.f, 4.f, -4.f, 4.f));
  cut.addInserted(map, sensor);
  for (mp::TargetRef t = 0; t < map.targetSize(); ++t) {
    const Eigen::Vector3f p = map.targetPosition(t);
    if (p.head<2>().cwiseAbs().maxCoeff() > 2.5f)
      continue; // the patch border keeps sparse neighbourhoods
    const ppi::PointGaussian want = fromScratch(map, t, c);
    const ppi::PointGaussian got = map.target(t).gaussian();
    ASSERT_TRUE(want.valid && got.valid) << "target " << t;
    EXPECT_LT((got.covariance() - want.covariance()).norm(),
              1e-3 * want.covariance().norm() + 1e-6)
        << "target " << t;
  }
}

TEST(IncrementalCutMap, NormalsFaceTheSensorThatInsertedTheirPoint)
{
  PublishingAtOnce f;
  mp::LocalMap& map = f.map;
  mp::IncrementalCutMap& cut = f.cut;
  // Seen from below first (every second row: not final), then from above (the rest):
  // the old points keep the side they were seen from when recomputed, the new ones
  // face the sensor that inserted them.
  const Eigen::Vector3d below(0, 0, -2), above(0, 0, 2);
  cut.follow(map, below);
  map.insert(patch(-4.f, 4.f, -4.f, 4.f, 0.6f));
  cut.addInserted(map, below);
  const std::size_t first = map.targetSize();
  std::vector<char> seen_below(first, 0); // a valid Gaussian after the first scan
  for (mp::TargetRef t = 0; t < first; ++t) {
    seen_below[t] = map.target(t).valid();
    if (seen_below[t]) {
      EXPECT_LT(map.target(t).gaussian().eigenvectors(2, 0), -0.99f) << "target " << t;
    }
  }
  cut.follow(map, above);
  map.insert(patch(-4.f, 4.f, -4.f, 4.f));
  cut.addInserted(map, above);
  std::size_t recomputed = 0;
  for (mp::TargetRef t = 0; t < map.targetSize(); ++t) {
    const mp::TargetPoint& tp = map.target(t);
    if (!tp.valid())
      continue;
    const float nz = tp.gaussian().eigenvectors(2, 0);
    if (t < first && seen_below[t]) {
      EXPECT_LT(nz, -0.99f) << "target " << t;
      recomputed += tp.final();
    } else // new, or first valid now: faces the sensor that sees it now
      EXPECT_GT(nz, 0.99f) << "target " << t;
    EXPECT_GT(tp.normal().z(), 0.99f); // the output normal still points up
  }
  EXPECT_GT(recomputed, first / 4);
}

TEST(IncrementalCutMap, TilesFollowTheSensorAndComeBackUnchanged)
{
  const mp::MapperConfig c = smallConfig();
  mp::LocalMap map(c.map, c.parallelism);
  mp::IncrementalCutMap cut(
      c.map, c.map_index, c.icp, c.fallback, c.parallelism, paramsOf(c));
  // A 200 m strip mapped along x.
  driveAlongX(map, cut, 200.0, 10.0, 5.f);
  const std::size_t at_end = checkSlots(cut);
  // Loaded: every target of a tile within r_max + radius; none beyond the unload
  // radius (r_max + radius + one tile).
  const double load = c.map.r_max + c.map.gaussian_radius;
  const double unload = load + c.map.tile_size;
  std::size_t near = 0, far = 0;
  for (std::size_t s = 0; s < cut.cloud()->size(); ++s) {
    const Eigen::Vector3f p = (*cut.cloud())[s].getVector3fMap();
    if (p.allFinite())
      far += (p.cast<double>() - Eigen::Vector3d(200, 0, 0)).norm() > unload + 20.0;
  }
  for (mp::TargetRef t = 0; t < map.targetSize(); ++t)
    near += (map.targetPosition(t).cast<double>() - Eigen::Vector3d(200, 0, 0)).norm()
            < load - 1.0;
  EXPECT_EQ(far, 0u);
  EXPECT_GE(at_end, near);
  EXPECT_LT(at_end, map.targetSize() / 2);
  // Going back to the start reloads the first tiles with the Gaussians they had.
  std::vector<ppi::PointGaussian> before;
  for (mp::TargetRef t = 0; t < 200; ++t)
    before.push_back(map.target(t).gaussian());
  cut.follow(map, Eigen::Vector3d(0, 0, 0));
  checkSlots(cut);
  std::size_t matched = 0;
  for (std::size_t s = 0; s < cut.cloud()->size(); ++s) {
    const Eigen::Vector3f p = (*cut.cloud())[s].getVector3fMap();
    if (!p.allFinite())
      continue;
    for (mp::TargetRef t = 0; t < 200; ++t)
      if (map.targetPosition(t) == p) {
        EXPECT_TRUE(
            ((*cut.gaussians())[s].covariance() - before[t].covariance()).isZero(1e-9));
        ++matched;
      }
  }
  EXPECT_EQ(matched, 200u);
  EXPECT_GT(cut.planeVariance(), 0.0);
}

// New points join the search at the rebuild's cadence (3 m or 10 scans), so that the
// scans in between register against one map rather than each against the last.
TEST(IncrementalCutMap, NewPointsJoinTheSearchAtTheRebuildCadence)
{
  const mp::MapperConfig c = smallConfig();
  ASSERT_EQ(c.map_index.rebuild_distance, 3.0);
  ASSERT_EQ(c.map_index.rebuild_max_scans, 10);
  mp::LocalMap map(c.map, c.parallelism);
  mp::IncrementalCutMap cut(
      c.map, c.map_index, c.icp, c.fallback, c.parallelism, paramsOf(c));
  const auto step = [&](double x, float y0, float width = 0.6f) {
    const Eigen::Vector3d sensor(x, 0, 0);
    cut.follow(map, sensor);
    map.insert(patch(-4.f, 4.f, y0, y0 + width));
    cut.addInserted(map, sensor);
  };
  // While the search holds fewer points than a registration needs
  // (fallback.min_correspondences), new points are published at once.
  step(0.0, -3.f, 0.6f); // 54 points
  ASSERT_LT(map.targetSize(), c.fallback.min_correspondences);
  EXPECT_EQ(cut.size(), map.targetSize());
  step(0.0, -2.f, 2.f); // 54 + 189 points, 0 m and 1 scan since: published all the same
  const std::size_t first = map.targetSize();
  ASSERT_GE(first, c.fallback.min_correspondences);
  ASSERT_EQ(cut.size(), first);
  step(1.0, 1.f); // 1 m on: pending
  step(2.5, 2.f); // 2.5 m from the last publication: pending
  EXPECT_EQ(cut.size(), first);
  ASSERT_GT(map.targetSize(), first);
  std::size_t nn;
  float d2;
  cut.search()->knnSearchWithin(map.targetPosition(first), 1, 0.01f, &nn, &d2);
  EXPECT_EQ(nn, mp::TargetGrid::npos) << "a pending point is found by the search";
  step(3.5, 3.f); // 3.5 m: the three pending scans are filed, with their Gaussians
  EXPECT_EQ(cut.size(), map.targetSize());
  checkSlots(cut);
  for (mp::TargetRef t = 0; t < map.targetSize(); ++t)
    EXPECT_TRUE(map.target(t).gaussian().valid) << "target " << t;
  // Standing still: published after ten scans.
  for (int i = 0; i < 9; ++i)
    step(3.5, 4.f + float(i));
  EXPECT_LT(cut.size(), map.targetSize());
  step(3.5, 13.f);
  EXPECT_EQ(cut.size(), map.targetSize());
  checkSlots(cut);
}

// Tiles loaded while their points are pending file each point once.
TEST(IncrementalCutMap, TilesLoadedWhilePointsArePendingFileThemOnce)
{
  const mp::MapperConfig c = smallConfig();
  mp::LocalMap map(c.map, c.parallelism);
  mp::IncrementalCutMap cut(
      c.map, c.map_index, c.icp, c.fallback, c.parallelism, paramsOf(c));
  // 1 m steps along a 120 m strip: new tiles appear (and load) between publications,
  // old ones unload.
  driveAlongX(map, cut, 120.0, 1.0, 20.f);
  const std::size_t live = checkSlots(cut); // one slot per point, each in the grid
  EXPECT_GT(live, 1000u);
  EXPECT_LT(live, map.targetSize());
}

} // namespace
