#include <pcl_penalty_icp/mapper/local_map.h>

#include <pcl/common/centroid.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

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

std::uint64_t
keyOf(const Eigen::Vector3i& c)
{
  return voxelKey(c.x(), c.y(), c.z());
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
VoxelHashMap::tagOf(std::uint64_t key)
{
  return static_cast<std::uint32_t>(mix(key) >> 32);
}

void
VoxelHashMap::grow()
{
  const std::size_t n = slots_.empty() ? 1024 : slots_.size() * 2;
  std::vector<std::uint64_t> old(n, kEmptySlot);
  old.swap(slots_);
  mask_ = n - 1;
  shift_ = 32;
  while ((std::size_t(1) << (32 - shift_)) < n)
    --shift_;
  for (const std::uint64_t s : old) {
    if (s == kEmptySlot)
      continue;
    std::size_t i = static_cast<std::uint32_t>(s >> 32) >> shift_;
    while (slots_[i] != kEmptySlot)
      i = (i + 1) & mask_;
    slots_[i] = s;
  }
}

void
TargetPoint::setGaussian(const PointGaussian& g, bool final)
{
  point_and_final_ = point() | (final ? kFinalBit : 0u);
  if (!g.valid || !g.eigenvalues.allFinite() || !(g.eigenvalues.minCoeff() > 0.f)) {
    std::fill(eigenvalues_, eigenvalues_ + 3, 0.f);
    std::fill(quaternion_, quaternion_ + 4, std::int16_t(0));
    return;
  }
  Eigen::Matrix3f R = g.eigenvectors;
  if (R.determinant() < 0.f)
    R.col(2) = -R.col(2); // a Gaussian does not depend on the eigenvectors' signs
  Eigen::Quaternionf q(R);
  q.normalize();
  if (q.w() < 0.f)
    q.coeffs() = -q.coeffs();
  for (int i = 0; i < 4; ++i)
    quaternion_[i] = static_cast<std::int16_t>(std::lround(q.coeffs()[i] * 32767.f));
  for (int i = 0; i < 3; ++i)
    eigenvalues_[i] = g.eigenvalues[i];
}

PointGaussian
TargetPoint::gaussian() const
{
  PointGaussian g;
  if (!valid())
    return g;
  Eigen::Quaternionf q(quaternion_[3], quaternion_[0], quaternion_[1], quaternion_[2]);
  q.normalize();
  g.eigenvectors = q.toRotationMatrix();
  g.eigenvalues = Eigen::Vector3f(eigenvalues_[0], eigenvalues_[1], eigenvalues_[2]);
  g.valid = true;
  return g;
}

Eigen::Vector3f
TargetPoint::normal() const
{
  // First column of the rotation matrix of q = (x, y, z, w).
  Eigen::Quaternionf q(quaternion_[3], quaternion_[0], quaternion_[1], quaternion_[2]);
  q.normalize();
  Eigen::Vector3f n(1.f - 2.f * (q.y() * q.y() + q.z() * q.z()),
                    2.f * (q.x() * q.y() + q.z() * q.w()),
                    2.f * (q.x() * q.z() - q.y() * q.w()));
  return n.z() < 0.f ? Eigen::Vector3f(-n) : n;
}

LocalMap::LocalMap(const MapperConfig& config)
: epsilon_(config.epsilon)
, target_leaf_(config.target_leaf)
, tile_size_(config.tile_size)
, touch_size_(2.0 * std::max(config.gaussian_radius, config.target_leaf))
{
  gaussian_params_.k_neighbours = config.gaussian_k;
  gaussian_params_.radius = config.gaussian_radius;
  gaussian_params_.min_neighbours = config.gaussian_min_neighbours;
}

std::uint64_t
LocalMap::targetKey(const Eigen::Vector3f& p) const
{
  return keyOf(cellOf(p, target_leaf_));
}

void
LocalMap::touch(const Eigen::Vector3f& p)
{
  const Eigen::Vector3i c = cellOf(p, touch_size_);
  const std::uint64_t key = keyOf(c);
  const auto key_of = [this](std::uint32_t i) { return keyOf(touched_[i].coord); };
  const std::uint32_t i = touched_index_.find(key, key_of);
  if (i != VoxelHashMap::kNone) {
    ++touched_[i].count;
    return;
  }
  reserveGently(touched_, 1);
  touched_.push_back({c, 1u});
  touched_index_.set(key, static_cast<std::uint32_t>(touched_.size() - 1), key_of);
}

std::uint32_t
LocalMap::touched(const Eigen::Vector3f& p) const
{
  // Cells are twice the Gaussian radius: the ball touches at most two per axis, the
  // point's own and the neighbour on the side of the nearer face.
  const Eigen::Vector3i c = cellOf(p, touch_size_);
  Eigen::Vector3i lo = c;
  for (int a = 0; a < 3; ++a)
    if (p[a] / touch_size_ - c[a] < 0.5)
      --lo[a];
  const auto key_of = [this](std::uint32_t i) { return keyOf(touched_[i].coord); };
  std::uint32_t sum = 0;
  for (int dx = 0; dx <= 1; ++dx)
    for (int dy = 0; dy <= 1; ++dy)
      for (int dz = 0; dz <= 1; ++dz) {
        const std::uint32_t i = touched_index_.find(
            voxelKey(lo.x() + dx, lo.y() + dy, lo.z() + dz), key_of);
        if (i != VoxelHashMap::kNone)
          sum += touched_[i].count;
      }
  return sum;
}

bool
LocalMap::hasPointWithin(const Eigen::Vector3f& p, float radius) const
{
  // Map points are chained per target voxel: look in every voxel the ball touches
  // (one to eight when radius <= target_leaf / 2).
  const Eigen::Vector3f r = Eigen::Vector3f::Constant(radius);
  const Eigen::Vector3i lo = cellOf(p - r, target_leaf_);
  const Eigen::Vector3i hi = cellOf(p + r, target_leaf_);
  const float r2 = radius * radius;
  const auto target_of
      = [this](std::uint32_t t) { return targetKey(xyz_[targets_[t].point()]); };
  for (int ix = lo.x(); ix <= hi.x(); ++ix)
    for (int iy = lo.y(); iy <= hi.y(); ++iy)
      for (int iz = lo.z(); iz <= hi.z(); ++iz) {
        const std::uint32_t t = target_voxels_.find(voxelKey(ix, iy, iz), target_of);
        if (t == VoxelHashMap::kNone)
          continue;
        for (std::uint32_t i = targets_[t].head_; i != kNoPoint; i = next_[i])
          if ((xyz_[i] - p).squaredNorm() < r2)
            return true;
      }
  return false;
}

std::uint32_t
LocalMap::tileFor(const Eigen::Vector3f& p)
{
  const Eigen::Vector3i c = cellOf(p, tile_size_);
  const std::uint64_t key = keyOf(c);
  const auto key_of = [this](std::uint32_t t) { return keyOf(tiles_[t].coord); };
  std::uint32_t t = tile_index_.find(key, key_of);
  if (t != VoxelHashMap::kNone)
    return t;
  t = static_cast<std::uint32_t>(tiles_.size());
  tiles_.push_back(Tile{{}, c});
  tile_index_.set(key, t, key_of);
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
  const auto target_of
      = [this](std::uint32_t t) { return targetKey(xyz_[targets_[t].point()]); };
  std::size_t added = 0;
  for (const auto& q : points_map) {
    const Eigen::Vector3f p(q.x, q.y, q.z);
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 5.0e4f)
      continue;
    if (hasPointWithin(p, eps))
      continue;
    const auto id = static_cast<std::uint32_t>(xyz_.size());
    xyz_.push_back(p);
    ++added;
    const std::uint64_t vkey = targetKey(p);
    std::uint32_t t = target_voxels_.find(vkey, target_of);
    if (t == VoxelHashMap::kNone) {
      // The first point of its voxel: a new registration point.
      t = static_cast<TargetRef>(targets_.size());
      reserveGently(targets_, 1);
      TargetPoint tp;
      tp.point_and_final_ = id;
      targets_.push_back(tp);
      target_voxels_.set(vkey, t, target_of);
      auto& tile = tiles_[tileFor(p)].targets;
      reserveGently(tile, 1);
      tile.push_back(t);
      touch(p);
    }
    next_.push_back(targets_[t].head_);
    targets_[t].head_ = id;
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
  const auto key_of = [this](std::uint32_t t) { return keyOf(tiles_[t].coord); };
  // Pass 1: the tiles that intersect the ball (and whether wholly inside), so that
  // the output is allocated once.
  std::vector<std::pair<std::uint32_t, bool>> picked;
  std::size_t count = 0;
  for (int ix = lo.x(); ix <= hi.x(); ++ix)
    for (int iy = lo.y(); iy <= hi.y(); ++iy)
      for (int iz = lo.z(); iz <= hi.z(); ++iz) {
        const std::uint32_t t = tile_index_.find(voxelKey(ix, iy, iz), key_of);
        if (t == VoxelHashMap::kNone)
          continue;
        bool inside = radius <= 0.0;
        if (radius > 0.0) {
          // Distance from the centre to the tile's box, and to its farthest corner.
          const Eigen::Vector3d bmin = Eigen::Vector3d(ix, iy, iz) * tile_size_;
          const Eigen::Vector3d bmax = bmin + Eigen::Vector3d::Constant(tile_size_);
          const Eigen::Vector3d d = (bmin - centre)
                                        .cwiseMax(centre - bmax)
                                        .cwiseMax(Eigen::Vector3d::Zero());
          if (d.squaredNorm() > r2)
            continue;
          const Eigen::Vector3d f
              = (bmin - centre).cwiseAbs().cwiseMax((bmax - centre).cwiseAbs());
          inside = f.squaredNorm() <= r2;
        }
        picked.emplace_back(t, inside);
        count += tiles_[t].targets.size();
      }
  // Pass 2: the points.
  cloud.reserve(count);
  refs.reserve(count);
  for (const auto& [t, inside] : picked)
    for (const TargetRef id : tiles_[t].targets) {
      const Eigen::Vector3f& p = xyz_[targets_[id].point()];
      if (!inside && (p.cast<double>() - centre).squaredNorm() > r2)
        continue;
      pcl::PointXYZ q;
      q.getVector3fMap() = p;
      cloud.push_back(q);
      refs.push_back(id);
    }
}

void
LocalMap::updateGaussians(const pcl::PointCloud<pcl::PointXYZ>& cloud,
                          const CutMapTree& tree,
                          const std::vector<TargetRef>& refs,
                          const Eigen::Vector3d& centre,
                          double radius,
                          PointGaussians& out)
{
  // Points closer than the Gaussian radius to the gathering sphere miss part of
  // their neighbourhood: computed, but again next time.
  const double inner = radius - gaussian_params_.radius;
  const double inner2 = radius > 0.0 && inner > 0.0 ? inner * inner : 0.0;
  out.resize(refs.size());
  const int k = std::max(gaussian_params_.k_neighbours, 0);
  const float r2
      = gaussian_params_.radius > 0.0 ? std::nextafter(
            static_cast<float>(gaussian_params_.radius * gaussian_params_.radius),
            std::numeric_limits<float>::infinity())
                                      : std::numeric_limits<float>::infinity();
  const auto n = static_cast<std::ptrdiff_t>(refs.size());
  // Pass 1: which points to (re)compute.
  std::vector<std::uint32_t> around(n, 0);
  std::vector<char> redo(n, 0);
#pragma omp parallel for schedule(static) if (n >= detail::kParallelGaussians)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const TargetPoint& tp = targets_[refs[i]];
    if (tp.final())
      continue;
    around[i] = touched(xyz_[tp.point()]);
    redo[i] = tp.computed_count_ == TargetPoint::kNever
              || around[i] > tp.computed_count_ + tp.computed_count_ / 4;
  }
  std::vector<std::ptrdiff_t> todo;
  for (std::ptrdiff_t i = 0; i < n; ++i)
    if (redo[i])
      todo.push_back(i);
  // Pass 2: their k nearest neighbours within the Gaussian radius, a block of queries
  // per FLANN call.
  const CutMapTree::BatchTree::ConstPtr batch = tree.batchTree();
  const auto m = static_cast<std::ptrdiff_t>(todo.size());
  const std::ptrdiff_t block = 128;
#pragma omp parallel if (m >= detail::kParallelGaussians)
  {
    std::vector<float> xyz;
    std::vector<std::size_t> nn;
    std::vector<float> d2;
    pcl::Indices idx;
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t b = 0; b < m; b += block) {
      const std::ptrdiff_t end = std::min(m, b + block);
      xyz.clear();
      for (std::ptrdiff_t j = b; j < end; ++j) {
        const pcl::PointXYZ& q = cloud[todo[j]];
        xyz.insert(xyz.end(), {q.x, q.y, q.z});
      }
      const auto rows = static_cast<std::size_t>(end - b);
      nn.resize(rows * k);
      d2.resize(rows * k);
      if (batch)
        batch->knnSearch(xyz.data(), rows, k, nn.data(), d2.data());
      else
        std::fill(d2.begin(), d2.end(), std::numeric_limits<float>::infinity());
      for (std::ptrdiff_t j = b; j < end; ++j) {
        const std::ptrdiff_t i = todo[j];
        const std::size_t* row_nn = nn.data() + (j - b) * k;
        const float* row_d2 = d2.data() + (j - b) * k;
        idx.clear();
        for (int c = 0; c < k && row_d2[c] < r2; ++c) // sorted; npos has +inf
          idx.push_back(static_cast<pcl::index_t>(row_nn[c]));
        const int found = static_cast<int>(idx.size());
        TargetPoint& tp = targets_[refs[i]];
        if (found >= gaussian_params_.min_neighbours) {
          Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
          Eigen::Vector4d mean;
          pcl::computeMeanAndCovarianceMatrix(cloud, idx, cov, mean);
          const PointGaussian g = gaussianFromCovariance(cov, gaussian_params_);
          tp.setGaussian(g, g.valid && found >= k);
        } else
          tp.setGaussian(PointGaussian(), false);
        const Eigen::Vector3f& p = xyz_[tp.point()];
        const bool cut
            = radius > 0.0
              && (inner2 == 0.0 || (p.cast<double>() - centre).squaredNorm() > inner2);
        tp.computed_count_ = cut ? TargetPoint::kNever : around[i];
      }
    }
  }
  for (std::ptrdiff_t i = 0; i < n; ++i)
    out[i] = targets_[refs[i]].gaussian();
}

std::size_t
LocalMap::memoryBytes() const
{
  std::size_t b
      = xyz_.capacity() * sizeof(Eigen::Vector3f)
        + next_.capacity() * sizeof(std::uint32_t) + target_voxels_.memoryBytes()
        + tile_index_.memoryBytes() + targets_.capacity() * sizeof(TargetPoint)
        + tiles_.capacity() * sizeof(Tile) + touched_.capacity() * sizeof(Touched)
        + touched_index_.memoryBytes();
  for (const auto& t : tiles_)
    b += t.targets.capacity() * sizeof(TargetRef);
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
    CutMapTree tree;
    tree.setInputCloud(cloud);
    PointGaussians g;
    updateGaussians(*cloud, tree, refs, Eigen::Vector3d::Zero(), 0.0, g);
  }
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  out->resize(xyz_.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < xyz_.size(); ++i) {
    auto& q = (*out)[i];
    q.getVector3fMap() = xyz_[i];
    q.normal_x = q.normal_y = q.normal_z = q.curvature = nan;
  }
  for (const TargetPoint& tp : targets_) {
    if (!tp.valid())
      continue;
    const Eigen::Vector3f n = tp.normal();
    const float curvature = tp.curvature();
    for (std::uint32_t i = tp.head_; i != kNoPoint; i = next_[i]) {
      auto& q = (*out)[i];
      q.normal_x = n.x();
      q.normal_y = n.y();
      q.normal_z = n.z();
      q.curvature = curvature;
    }
  }
  return out;
}

} // namespace mapper
} // namespace pcl_penalty_icp
