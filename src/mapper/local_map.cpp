#include <pcl_penalty_icp/mapper/local_map.h>

#include <pcl/common/centroid.h>

#include <algorithm>
#include <cmath>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

std::uint64_t
mix(std::uint64_t x)
{
  // splitmix64 finaliser
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

constexpr std::uint64_t kEmpty = ~std::uint64_t(0);

template <typename T>
void
reserveGently(std::vector<T>& v, std::size_t extra)
{
  // 1.25x growth instead of the library's 2x: the map is the program's memory.
  if (v.size() + extra > v.capacity())
    v.reserve(std::max(v.size() + extra, v.capacity() + v.capacity() / 4 + 1024));
}

Eigen::Vector3i
cellOf(const Eigen::Vector3f& p, double size)
{
  return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / size)),
                         static_cast<int>(std::floor(p.y() / size)),
                         static_cast<int>(std::floor(p.z() / size)));
}

} // namespace

std::uint64_t
voxelKey(std::int64_t ix, std::int64_t iy, std::int64_t iz)
{
  constexpr std::int64_t m = (1 << 21) - 1;
  return (static_cast<std::uint64_t>(ix & m) << 42)
         | (static_cast<std::uint64_t>(iy & m) << 21)
         | static_cast<std::uint64_t>(iz & m);
}

std::uint32_t
VoxelHashMap::find(std::uint64_t key) const
{
  if (keys_.empty())
    return kNone;
  for (std::uint64_t i = mix(key) & mask_;; i = (i + 1) & mask_) {
    if (keys_[i] == key)
      return values_[i];
    if (keys_[i] == kEmpty)
      return kNone;
  }
}

void
VoxelHashMap::set(std::uint64_t key, std::uint32_t value)
{
  if ((size_ + 1) * 100 > keys_.size() * 85)
    grow();
  for (std::uint64_t i = mix(key) & mask_;; i = (i + 1) & mask_) {
    if (keys_[i] == key) {
      values_[i] = value;
      return;
    }
    if (keys_[i] == kEmpty) {
      keys_[i] = key;
      values_[i] = value;
      ++size_;
      return;
    }
  }
}

void
VoxelHashMap::grow()
{
  const std::size_t n = keys_.empty() ? 1024 : keys_.size() * 2;
  std::vector<std::uint64_t> old_keys(n, kEmpty);
  std::vector<std::uint32_t> old_values(n, kNone);
  old_keys.swap(keys_);
  old_values.swap(values_);
  mask_ = n - 1;
  size_ = 0;
  for (std::size_t i = 0; i < old_keys.size(); ++i)
    if (old_keys[i] != kEmpty)
      set(old_keys[i], old_values[i]);
}

LocalMap::LocalMap(const MapperConfig& config)
: epsilon_(config.epsilon)
, target_leaf_(config.target_leaf)
, tile_size_(config.tile_size)
{
  gaussian_params_.k_neighbours = config.gaussian_k;
  gaussian_params_.radius = config.gaussian_radius;
  gaussian_params_.min_neighbours = config.gaussian_min_neighbours;
}

bool
LocalMap::hasPointWithin(const Eigen::Vector3f& p, float radius) const
{
  const Eigen::Vector3i c = cellOf(p, epsilon_);
  const float r2 = radius * radius;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        std::uint32_t i = cells_.find(voxelKey(c.x() + dx, c.y() + dy, c.z() + dz));
        for (; i != VoxelHashMap::kNone; i = next_[i])
          if ((xyz_[i] - p).squaredNorm() < r2)
            return true;
      }
  return false;
}

std::uint32_t
LocalMap::tileFor(const Eigen::Vector3f& p)
{
  const Eigen::Vector3i c = cellOf(p, tile_size_);
  const std::uint64_t key = voxelKey(c.x(), c.y(), c.z());
  std::uint32_t t = tile_index_.find(key);
  if (t != VoxelHashMap::kNone)
    return t;
  t = static_cast<std::uint32_t>(tiles_.size());
  tiles_.push_back(Tile{{}, c});
  tile_index_.set(key, t);
  if (tiles_.size() == 1) {
    tile_min_ = tile_max_ = c;
  } else {
    tile_min_ = tile_min_.cwiseMin(c);
    tile_max_ = tile_max_.cwiseMax(c);
  }
  return t;
}

std::size_t
LocalMap::insert(const pcl::PointCloud<pcl::PointXYZ>& points_map)
{
  reserveGently(xyz_, points_map.size());
  reserveGently(next_, points_map.size());
  const float eps = static_cast<float>(epsilon_);
  std::size_t added = 0;
  for (const auto& q : points_map) {
    const Eigen::Vector3f p(q.x, q.y, q.z);
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 5.0e4f)
      continue;
    if (hasPointWithin(p, eps))
      continue;
    const Eigen::Vector3i c = cellOf(p, epsilon_);
    const std::uint64_t key = voxelKey(c.x(), c.y(), c.z());
    const auto id = static_cast<std::uint32_t>(xyz_.size());
    xyz_.push_back(p);
    next_.push_back(cells_.find(key));
    cells_.set(key, id);
    ++added;
    const Eigen::Vector3i v = cellOf(p, target_leaf_);
    const std::uint64_t vkey = voxelKey(v.x(), v.y(), v.z());
    if (target_voxels_.find(vkey) == VoxelHashMap::kNone) {
      const std::uint32_t t = tileFor(p);
      TargetPoint tp;
      tp.x = p.x();
      tp.y = p.y();
      tp.z = p.z();
      tiles_[t].points.push_back(tp);
      target_voxels_.set(vkey, static_cast<std::uint32_t>(target_refs_.size()));
      target_refs_.push_back(
          {t, static_cast<std::uint32_t>(tiles_[t].points.size() - 1)});
      ++num_targets_;
    }
  }
  return added;
}

void
LocalMap::gatherTarget(const Eigen::Vector3d& centre,
                       double radius,
                       pcl::PointCloud<pcl::PointXYZ>& cloud,
                       std::vector<TargetRef>& refs) const
{
  cloud.clear();
  refs.clear();
  if (tiles_.empty())
    return;
  Eigen::Vector3i lo = tile_min_, hi = tile_max_;
  if (radius > 0.0) {
    const Eigen::Vector3f c = centre.cast<float>();
    lo = lo.cwiseMax(cellOf(c - Eigen::Vector3f::Constant(radius), tile_size_));
    hi = hi.cwiseMin(cellOf(c + Eigen::Vector3f::Constant(radius), tile_size_));
  }
  const double r2 = radius * radius;
  for (int ix = lo.x(); ix <= hi.x(); ++ix)
    for (int iy = lo.y(); iy <= hi.y(); ++iy)
      for (int iz = lo.z(); iz <= hi.z(); ++iz) {
        const std::uint32_t t = tile_index_.find(voxelKey(ix, iy, iz));
        if (t == VoxelHashMap::kNone)
          continue;
        if (radius > 0.0) {
          // Distance from the centre to the tile's box.
          const Eigen::Vector3d bmin = Eigen::Vector3d(ix, iy, iz) * tile_size_;
          const Eigen::Vector3d bmax = bmin + Eigen::Vector3d::Constant(tile_size_);
          const Eigen::Vector3d d = (bmin - centre)
                                        .cwiseMax(centre - bmax)
                                        .cwiseMax(Eigen::Vector3d::Zero());
          if (d.squaredNorm() > r2)
            continue;
        }
        const auto& pts = tiles_[t].points;
        for (std::uint32_t i = 0; i < pts.size(); ++i) {
          const auto& p = pts[i];
          if (radius > 0.0
              && (Eigen::Vector3d(p.x, p.y, p.z) - centre).squaredNorm() > r2)
            continue;
          pcl::PointXYZ q;
          q.x = p.x;
          q.y = p.y;
          q.z = p.z;
          cloud.push_back(q);
          refs.push_back({t, i});
        }
      }
}

void
LocalMap::updateGaussians(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                          const pcl::search::KdTree<pcl::PointXYZ>& tree,
                          const std::vector<TargetRef>& refs,
                          PointGaussians& out)
{
  out.resize(refs.size());
  const int k = gaussian_params_.k_neighbours;
  const float r2
      = static_cast<float>(gaussian_params_.radius * gaussian_params_.radius);
  const auto n = static_cast<std::ptrdiff_t>(refs.size());
#pragma omp parallel
  {
    pcl::Indices idx;
    std::vector<float> d2;
    pcl::Indices kept;
#pragma omp for schedule(dynamic, 256)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      TargetPoint& tp = tiles_[refs[i].tile].points[refs[i].index];
      if (!tp.gaussian_final) {
        tree.nearestKSearch(cloud[i], k, idx, d2);
        kept.clear();
        for (std::size_t j = 0; j < idx.size(); ++j)
          if (d2[j] <= r2)
            kept.push_back(idx[j]);
        if (static_cast<int>(kept.size()) >= gaussian_params_.min_neighbours) {
          Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
          Eigen::Vector4d mean;
          pcl::computeMeanAndCovarianceMatrix(cloud, kept, cov, mean);
          tp.gaussian = gaussianFromCovariance(cov, gaussian_params_);
          tp.gaussian_final = tp.gaussian.valid && static_cast<int>(kept.size()) >= k;
        } else
          tp.gaussian.valid = false;
      }
      out[i] = tp.gaussian;
    }
  }
}

std::size_t
LocalMap::memoryBytes() const
{
  std::size_t b = xyz_.capacity() * sizeof(Eigen::Vector3f)
                  + next_.capacity() * sizeof(std::uint32_t) + cells_.memoryBytes()
                  + target_voxels_.memoryBytes() + tile_index_.memoryBytes()
                  + target_refs_.capacity() * sizeof(TargetRef)
                  + tiles_.capacity() * sizeof(Tile);
  for (const auto& t : tiles_)
    b += t.points.capacity() * sizeof(TargetPoint);
  return b;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr
LocalMap::points() const
{
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  out->resize(xyz_.size());
  for (std::size_t i = 0; i < xyz_.size(); ++i)
    (*out)[i].getVector3fMap() = xyz_[i];
  return out;
}

pcl::PointCloud<pcl::PointNormal>::Ptr
LocalMap::pointsWithNormals()
{
  // Gaussians of every target point not computed yet (e.g. prior mode).
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::vector<TargetRef> refs;
  gatherTarget(Eigen::Vector3d::Zero(), 0.0, *cloud, refs);
  if (!cloud->empty()) {
    pcl::search::KdTree<pcl::PointXYZ> tree;
    tree.setInputCloud(cloud);
    PointGaussians g;
    updateGaussians(*cloud, tree, refs, g);
  }
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  out->resize(xyz_.size());
  for (std::size_t i = 0; i < xyz_.size(); ++i) {
    auto& q = (*out)[i];
    q.getVector3fMap() = xyz_[i];
    q.normal_x = q.normal_y = q.normal_z = q.curvature
        = std::numeric_limits<float>::quiet_NaN();
    const Eigen::Vector3i v = cellOf(xyz_[i], target_leaf_);
    const std::uint32_t r = target_voxels_.find(voxelKey(v.x(), v.y(), v.z()));
    if (r == VoxelHashMap::kNone)
      continue;
    const PointGaussian& g = target(target_refs_[r]).gaussian;
    if (!g.valid)
      continue;
    Eigen::Vector3f n = g.eigenvectors.col(0);
    if (n.z() < 0.f)
      n = -n;
    q.normal_x = n.x();
    q.normal_y = n.y();
    q.normal_z = n.z();
    q.curvature = g.eigenvalues(0) / g.eigenvalues.sum();
  }
  return out;
}

} // namespace mapper
} // namespace pcl_penalty_icp
