
#include <pcl_penalty_icp/mapper/incremental_cut_map.h>

#include <pcl_penalty_icp/omp_exception.h>

#include <pcl/common/centroid.h>

#include <algorithm>
#include <limits>

namespace pcl_penalty_icp {
namespace mapper {

namespace {
/// Grid cells per correspondence distance: with cells of twice the reach a query
/// reads its own cell and at most seven others, about 2.4 on the mini forest (42
/// points) against 5.3 cells (14 points) with cells of the reach, which measured
/// 1.3x slower (lookups cost more than the points they skip).
constexpr double kCellPerReach = 2.0;

/// Loaded Gaussians sampled for the plane variance (its median within ~1%).
constexpr std::size_t kScaleSample = 20000;

// A non-final Gaussian's TargetPoint::computed_count_: the neighbours it was computed
// from (low 16 bits) and the new registration points counted in its neighbourhood
// since (high 16 bits); kNever: to be computed.
std::uint32_t
packCount(std::uint32_t found, std::uint32_t gained)
{
  return std::min<std::uint32_t>(found, 0xffffu)
         | (std::min<std::uint32_t>(gained, 0x7fffu) << 16);
}

} // namespace

IncrementalCutMap::IncrementalCutMap(const MapConfig& map,
                                     const MapIndexConfig& index,
                                     const IcpConfig& icp,
                                     const FallbackConfig& fallback,
                                     const Parallelism& parallelism,
                                     const GaussianEstimationParams& params)
: load_radius_(map.r_max > 0.0 ? map.r_max + map.gaussian_radius : 0.0)
, unload_radius_(map.r_max > 0.0 ? load_radius_ + 0.25 * map.tile_size : 0.0)
, ball_radius_(map.r_max > 0.0
                   ? std::max(map.r_max - fallback.max_translation, 0.5 * map.r_max)
                   : 0.0)
, min_points_(fallback.min_correspondences)
, publish_distance_(index.rebuild_distance)
, publish_scans_(index.rebuild_max_scans)
, params_(params)
, parallelism_(parallelism)
, cloud_(pcl::make_shared<Cloud>())
, gaussians_(pcl::make_shared<PointGaussians>())
, grid_(pcl::make_shared<TargetGrid>(cloud_,
                                     kCellPerReach * icp.max_correspondence_distance,
                                     icp.max_correspondence_distance))
, gaussian_reach_(static_cast<float>(
      params.radius > 0.0 ? params.radius : 2.0 * icp.max_correspondence_distance))
{}

std::uint32_t
IncrementalCutMap::addSlot(TargetRef ref, const Eigen::Vector3f& p)
{
  std::uint32_t s;
  if (!free_.empty()) {
    s = free_.back();
    free_.pop_back();
  } else {
    s = static_cast<std::uint32_t>(cloud_->size());
    spare_points_.reserveFor(cloud_->points, 1);
    spare_gaussians_.reserveFor(*gaussians_, 1);
    spare_refs_.reserveFor(slot_ref_, 1);
    cloud_->push_back(pcl::PointXYZ());
    gaussians_->emplace_back();
    slot_ref_.push_back(kNoSlot);
  }
  (*cloud_)[s].getVector3fMap() = p;
  (*gaussians_)[s] = PointGaussian();
  slot_ref_[s] = ref;
  slot_of_[ref] = s;
  grid_->insert(s, p);
  return s;
}

void
IncrementalCutMap::load(LocalMap& map,
                        std::uint32_t tile,
                        std::vector<std::uint32_t>& todo)
{
  for (const TargetRef ref : map.tiles().targetsOf(tile)) {
    if (ref < slot_of_.size() && slot_of_[ref] == kPending)
      continue; // filed at the next publication
    const std::uint32_t s = addSlot(ref, map.targetPosition(ref));
    const TargetPoint& tp = map.target(ref);
    (*gaussians_)[s] = tp.gaussian();
    if (tp.computed_count_ == TargetPoint::kNever)
      todo.push_back(s);
  }
  loaded_[tile] = 1;
  loaded_list_.push_back(tile);
}

void
IncrementalCutMap::unload(LocalMap& map, std::uint32_t tile)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const TargetRef ref : map.tiles().targetsOf(tile)) {
    const std::uint32_t s = ref < slot_of_.size() ? slot_of_[ref] : kNoSlot;
    if (s == kNoSlot || s == kPending)
      continue;
    grid_->erase(s, (*cloud_)[s].getVector3fMap());
    (*cloud_)[s].x = (*cloud_)[s].y = (*cloud_)[s].z = nan;
    (*gaussians_)[s] = PointGaussian();
    slot_ref_[s] = kNoSlot;
    slot_of_[ref] = kNoSlot;
    free_.push_back(s);
  }
  loaded_[tile] = 0;
}

bool
IncrementalCutMap::complete(const LocalMap& map, const Eigen::Vector3f& p) const
{
  const TargetTiles& tiles = map.tiles();
  const double ts = tiles.tileSize();
  const Eigen::Vector3f r = Eigen::Vector3f::Constant(gaussian_reach_);
  const Eigen::Vector3i lo = voxelCell(p - r, ts), hi = voxelCell(p + r, ts);
  for (int ix = lo.x(); ix <= hi.x(); ++ix)
    for (int iy = lo.y(); iy <= hi.y(); ++iy)
      for (int iz = lo.z(); iz <= hi.z(); ++iz) {
        const Eigen::Vector3f centre
            = ((Eigen::Vector3d(ix, iy, iz) + Eigen::Vector3d::Constant(0.5)) * ts)
                  .cast<float>();
        const std::uint32_t t = tiles.tileAt(centre);
        if (t != VoxelHashMap::kNone && !isLoaded(t))
          return false;
      }
  return true;
}

void
IncrementalCutMap::compute(LocalMap& map,
                           const std::vector<std::uint32_t>& slots,
                           std::vector<std::uint32_t>* neighbours,
                           const Eigen::Vector3f& viewpoint,
                           const std::vector<Eigen::Vector3f>* viewpoints)
{
  const auto n = static_cast<std::ptrdiff_t>(slots.size());
  const int k = std::max(params_.k_neighbours, 1);
  std::vector<PointGaussian> g(n);
  std::vector<int> found(n, 0);
  if (neighbours)
    neighbours->assign(static_cast<std::size_t>(n) * k, kNoSlot);
  OmpExceptionGuard guard;
  const bool parallel
      = static_cast<std::size_t>(n) >= parallelism_.min_points_for_threads_gaussians;
#pragma omp parallel if (parallel) num_threads(parallelism_.ompThreads())
  {
    std::vector<std::size_t> nn(k);
    std::vector<float> d2(k);
    pcl::Indices idx;
    // Dense and sparse parts of the map cost differently per point: dynamic blocks.
#pragma omp for schedule(dynamic, 64)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      guard.run([&] {
        const Eigen::Vector3f p = (*cloud_)[slots[i]].getVector3fMap();
        grid_->knnSearchWithin(p, k, gaussian_reach_, nn.data(), d2.data());
        idx.clear();
        for (int c = 0; c < k && nn[c] != TargetGrid::npos; ++c)
          idx.push_back(static_cast<pcl::index_t>(nn[c]));
        found[i] = static_cast<int>(idx.size());
        if (neighbours)
          for (std::size_t c = 0; c < idx.size(); ++c)
            (*neighbours)[i * k + c] = static_cast<std::uint32_t>(idx[c]);
        if (found[i] >= params_.min_neighbours) {
          Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
          Eigen::Vector4d mean;
          pcl::computeMeanAndCovarianceMatrix(*cloud_, idx, cov, mean);
          g[i] = gaussianFromCovariance(cov, params_);
        }
      });
    }
  }
  guard.rethrow();
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const std::uint32_t s = slots[i];
    TargetPoint& tp = map.target(slot_ref_[s]);
    if (found[i] >= params_.min_neighbours) {
      orientAsBefore(g[i],
                     tp,
                     (*cloud_)[s].getVector3fMap(),
                     viewpoints ? (*viewpoints)[i] : viewpoint);
      tp.setGaussian(g[i], g[i].valid && found[i] >= k);
    } else
      tp.setGaussian(PointGaussian(), false);
    (*gaussians_)[s] = tp.gaussian();
    if (complete(map, (*cloud_)[s].getVector3fMap()))
      tp.computed_count_ = packCount(static_cast<std::uint32_t>(found[i]), 0);
    else {
      tp.computed_count_ = TargetPoint::kNever;
      incomplete_.push_back(s);
    }
  }
}

std::size_t
IncrementalCutMap::follow(LocalMap& map, const Eigen::Vector3d& sensor)
{
  const TargetTiles& tiles = map.tiles();
  grid_->setBall(sensor.cast<float>(), static_cast<float>(ball_radius_));
  loaded_.resize(tiles.tileCount(), 0);
  slot_of_.resize(map.targetSize(), kNoSlot);
  std::size_t changes = 0;
  std::vector<std::uint32_t> todo;
  tiles.forEachTileWithin(sensor, load_radius_, [&](std::uint32_t t) {
    if (!loaded_[t]) {
      load(map, t, todo);
      ++changes;
    }
  });
  if (unload_radius_ > 0.0) {
    std::size_t kept = 0;
    for (const std::uint32_t t : loaded_list_) {
      if (tiles.distanceTo(t, sensor) > unload_radius_) {
        unload(map, t);
        ++changes;
      } else
        loaded_list_[kept++] = t;
    }
    loaded_list_.resize(kept);
  }
  if (changes > 0) {
    // Gaussians whose ball was cut by a tile that is now loaded.
    std::vector<std::uint32_t> waiting;
    waiting.swap(incomplete_);
    for (const std::uint32_t s : waiting) {
      const TargetRef ref = slot_ref_[s];
      if (ref == kNoSlot || map.target(ref).computed_count_ != TargetPoint::kNever)
        continue;
      if (complete(map, (*cloud_)[s].getVector3fMap()))
        todo.push_back(s);
      else
        incomplete_.push_back(s);
    }
    std::sort(todo.begin(), todo.end());
    todo.erase(std::unique(todo.begin(), todo.end()), todo.end());
    compute(map, todo, nullptr, sensor.cast<float>());
  }
  updateScale(sensor);
  return changes;
}

void
IncrementalCutMap::addInserted(LocalMap& map, const Eigen::Vector3d& sensor)
{
  slot_of_.resize(map.targetSize(), kNoSlot);
  for (const TargetRef ref : map.newTargets()) {
    pending_.push_back(ref);
    pending_sensors_.push_back(sensor.cast<float>());
    slot_of_[ref] = kPending;
  }
  ++scans_pending_;
  // The rebuild's cadence: a scan registers against the map as it was at the last
  // publication, not against the scan before it, so registration errors chain once
  // per publication instead of once per scan.
  const bool due = grid_->size() < min_points_ || scans_pending_ >= publish_scans_
                   || (sensor - publish_centre_).norm() > publish_distance_;
  if (!pending_.empty() && due)
    publish(map, sensor);
  // A slice of the slot arrays' next buffers: 32k slots, 2.3 MB, per scan.
  constexpr std::size_t kSpareSlotsPerScan = 32768;
  spare_points_.prepare(cloud_->points, kSpareSlotsPerScan);
  spare_gaussians_.prepare(*gaussians_, kSpareSlotsPerScan);
  spare_refs_.prepare(slot_ref_, kSpareSlotsPerScan);
}

void
IncrementalCutMap::publish(LocalMap& map, const Eigen::Vector3d& sensor)
{
  publish_centre_ = sensor;
  scans_pending_ = 0;
  std::vector<TargetRef> news;
  news.swap(pending_);
  std::vector<Eigen::Vector3f> news_sensors;
  news_sensors.swap(pending_sensors_);
  for (const TargetRef ref : news)
    slot_of_[ref] = kNoSlot;
  const TargetTiles& tiles = map.tiles();
  const std::size_t known = published_tiles_; // tiles at the last publication
  loaded_.resize(tiles.tileCount(), 0);
  published_tiles_ = loaded_.size();
  std::vector<std::uint32_t> added;
  std::vector<Eigen::Vector3f> added_sensors;
  added.reserve(news.size());
  added_sensors.reserve(news.size());
  for (std::size_t n = 0; n < news.size(); ++n) {
    const TargetRef ref = news[n];
    const Eigen::Vector3f& p = map.targetPosition(ref);
    const std::uint32_t t = tiles.tileAt(p);
    if (!loaded_[t]) {
      // A tile created since the last publication holds only pending points: it is
      // loaded by filing them one by one. An older unloaded tile gets them when it
      // loads.
      if (t < known
          || !(load_radius_ <= 0.0 || tiles.distanceTo(t, sensor) <= load_radius_))
        continue;
      loaded_[t] = 1;
      loaded_list_.push_back(t);
    }
    added.push_back(addSlot(ref, p));
    added_sensors.push_back(news_sensors[n]);
  }
  std::vector<std::uint32_t> neighbours;
  compute(map, added, &neighbours, sensor.cast<float>(), &added_sensors);
  // Older non-final Gaussians that a new point joined the neighbourhood of.
  const int k = std::max(params_.k_neighbours, 1);
  if (++epoch_ == 0) { // wrapped: forget every old mark
    std::fill(fresh_.begin(), fresh_.end(), 0u);
    epoch_ = 1;
  }
  fresh_.resize(cloud_->size(), 0);
  for (const std::uint32_t s : added)
    fresh_[s] = epoch_;
  std::vector<std::uint32_t> redo;
  for (std::size_t i = 0; i < added.size(); ++i)
    for (int c = 0; c < k; ++c) {
      const std::uint32_t s = neighbours[i * k + c];
      if (s == kNoSlot)
        break;
      if (fresh_[s] == epoch_)
        continue;
      TargetPoint& tp = map.target(slot_ref_[s]);
      if (tp.final() || tp.computed_count_ == TargetPoint::kNever)
        continue;
      const std::uint32_t from = tp.computed_count_ & 0xffffu;
      const std::uint32_t gained = (tp.computed_count_ >> 16) + 1;
      if (4 * gained >= std::max<std::uint32_t>(from, 1)) {
        tp.computed_count_ = TargetPoint::kNever; // counted once
        redo.push_back(s);
      } else
        tp.computed_count_ = packCount(from, gained);
    }
  compute(map, redo, nullptr, sensor.cast<float>());
}

void
IncrementalCutMap::updateScale(const Eigen::Vector3d& sensor)
{
  ++scans_since_scale_;
  if (have_scale_ && (sensor - scale_centre_).norm() <= publish_distance_
      && scans_since_scale_ < publish_scans_)
    return;
  const std::size_t n = gaussians_->size();
  const std::size_t stride = std::max<std::size_t>(1, n / kScaleSample);
  PointGaussians sample;
  sample.reserve(n / stride + 1);
  for (std::size_t i = 0; i < n; i += stride)
    if ((*gaussians_)[i].valid)
      sample.push_back((*gaussians_)[i]);
  plane_variance_ = medianPlaneVariance(sample);
  have_scale_ = plane_variance_ > 0.0;
  scale_centre_ = sensor;
  scans_since_scale_ = 0;
}

std::size_t
IncrementalCutMap::memoryBytes() const
{
  return cloud_->points.capacity() * sizeof(pcl::PointXYZ)
         + gaussians_->capacity() * sizeof(PointGaussian) + grid_->memoryBytes()
         + slot_of_.memoryBytes() + spare_points_.memoryBytes()
         + spare_gaussians_.memoryBytes() + spare_refs_.memoryBytes()
         + (slot_ref_.capacity() + free_.capacity() + fresh_.capacity()
            + loaded_list_.capacity() + incomplete_.capacity() + pending_.capacity())
               * sizeof(std::uint32_t)
         + pending_sensors_.capacity() * sizeof(Eigen::Vector3f) + loaded_.capacity();
}

} // namespace mapper
} // namespace pcl_penalty_icp
