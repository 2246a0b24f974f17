#include <pcl_penalty_icp/mapper/cut_map_tree.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl_penalty_icp {
namespace mapper {

namespace {
constexpr std::uint32_t kLeafSize = 12;
} // namespace

/// The k best (index, squared distance) so far, sorted ascending; `worst` bounds the
/// search (the k-th distance once full, else the search radius).
struct CutMapTree::Heap
{
  Heap(int k, float max_d2, pcl::Indices& idx, std::vector<float>& d2)
  : k(k)
  , worst(max_d2)
  , idx(idx)
  , d2(d2)
  {
    idx.clear();
    d2.clear();
  }
  void
  add(std::uint32_t i, float d)
  {
    if (!(d < worst))
      return;
    if (static_cast<int>(d2.size()) < k) {
      d2.push_back(d);
      idx.push_back(static_cast<pcl::index_t>(i));
    }
    // Insertion: shift larger ones up by one (the last one falls off when full).
    std::size_t j = d2.size() - 1;
    for (; j > 0 && d2[j - 1] > d; --j) {
      d2[j] = d2[j - 1];
      idx[j] = idx[j - 1];
    }
    d2[j] = d;
    idx[j] = static_cast<pcl::index_t>(i);
    if (static_cast<int>(d2.size()) == k)
      worst = d2.back();
  }
  int k;
  float worst;
  pcl::Indices& idx;
  std::vector<float>& d2;
};

void
CutMapTree::setInputCloud(const PointCloudConstPtr& cloud,
                          const IndicesConstPtr& indices)
{
  input_ = cloud;
  indices_ = indices;
  items_.clear();
  nodes_.clear();
  if (!cloud)
    return;
  const std::size_t n = indices ? indices->size() : cloud->size();
  items_.reserve(n);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (std::size_t j = 0; j < n; ++j) {
    const auto i = indices ? static_cast<std::size_t>((*indices)[j]) : j;
    const pcl::PointXYZ& p = (*cloud)[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      continue;
    items_.push_back({{p.x, p.y, p.z}, static_cast<std::uint32_t>(i)});
    lo = lo.cwiseMin(p.getVector3fMap());
    hi = hi.cwiseMax(p.getVector3fMap());
  }
  if (items_.empty())
    return;
  nodes_.reserve(2 * items_.size() / kLeafSize + 2);
  build(0, static_cast<std::uint32_t>(items_.size()), lo, hi);
}

void
CutMapTree::build(std::uint32_t begin,
                  std::uint32_t end,
                  Eigen::Vector3f lo,
                  Eigen::Vector3f hi)
{
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  if (end - begin <= kLeafSize) {
    nodes_[id].begin = begin;
    nodes_[id].end = end;
    return;
  }
  // Split the cell's longest side at the median point.
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(
      items_.begin() + begin,
      items_.begin() + mid,
      items_.begin() + end,
      [axis](const Item& a, const Item& b) { return a.p[axis] < b.p[axis]; });
  const float split = items_[mid].p[axis];
  nodes_[id].axis = axis;
  nodes_[id].split = split;
  Eigen::Vector3f left_hi = hi, right_lo = lo;
  left_hi[axis] = split;
  right_lo[axis] = split;
  build(begin, mid, lo, left_hi);
  nodes_[id].right = static_cast<std::uint32_t>(nodes_.size());
  build(mid, end, right_lo, hi);
}

void
CutMapTree::search(std::uint32_t node, const float* q, Heap& heap) const
{
  const Node& nd = nodes_[node];
  if (nd.axis < 0) {
    for (std::uint32_t i = nd.begin; i < nd.end; ++i) {
      const float* p = items_[i].p;
      const float dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      heap.add(items_[i].index, dx * dx + dy * dy + dz * dz);
    }
    return;
  }
  const float diff = q[nd.axis] - nd.split;
  const std::uint32_t near = diff < 0.f ? node + 1 : nd.right;
  const std::uint32_t far = diff < 0.f ? nd.right : node + 1;
  search(near, q, heap);
  if (diff * diff < heap.worst)
    search(far, q, heap);
}

int
CutMapTree::nearestWithin(const Eigen::Vector3f& q,
                          int k,
                          float max_sqr_distance,
                          pcl::Indices& k_indices,
                          std::vector<float>& k_sqr_distances) const
{
  Heap heap(k, max_sqr_distance, k_indices, k_sqr_distances);
  if (nodes_.empty() || k <= 0 || !q.allFinite())
    return 0;
  k_indices.reserve(k);
  k_sqr_distances.reserve(k);
  search(0, q.data(), heap);
  return static_cast<int>(k_indices.size());
}

int
CutMapTree::nearestKSearch(const pcl::PointXYZ& point,
                           int k,
                           pcl::Indices& k_indices,
                           std::vector<float>& k_sqr_distances) const
{
  return nearestWithin(point.getVector3fMap(),
                       k,
                       std::numeric_limits<float>::infinity(),
                       k_indices,
                       k_sqr_distances);
}

void
CutMapTree::searchRadius(std::uint32_t node,
                         const float* q,
                         float r2,
                         pcl::Indices& out,
                         std::vector<float>& d2) const
{
  const Node& nd = nodes_[node];
  if (nd.axis < 0) {
    for (std::uint32_t i = nd.begin; i < nd.end; ++i) {
      const float* p = items_[i].p;
      const float dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
      const float d = dx * dx + dy * dy + dz * dz;
      if (d <= r2) {
        out.push_back(static_cast<pcl::index_t>(items_[i].index));
        d2.push_back(d);
      }
    }
    return;
  }
  const float diff = q[nd.axis] - nd.split;
  if (diff < 0.f || diff * diff <= r2)
    searchRadius(node + 1, q, r2, out, d2);
  if (diff >= 0.f || diff * diff <= r2)
    searchRadius(nd.right, q, r2, out, d2);
}

int
CutMapTree::radiusSearch(const pcl::PointXYZ& point,
                         double radius,
                         pcl::Indices& k_indices,
                         std::vector<float>& k_sqr_distances,
                         unsigned int max_nn) const
{
  k_indices.clear();
  k_sqr_distances.clear();
  const Eigen::Vector3f q = point.getVector3fMap();
  if (nodes_.empty() || !q.allFinite())
    return 0;
  const auto r2 = static_cast<float>(radius * radius);
  if (max_nn > 0 && max_nn < items_.size()) {
    // The max_nn nearest within the radius (inclusive).
    return nearestWithin(q,
                         static_cast<int>(max_nn),
                         std::nextafter(r2, std::numeric_limits<float>::infinity()),
                         k_indices,
                         k_sqr_distances);
  }
  searchRadius(0, q.data(), r2, k_indices, k_sqr_distances);
  if (sorted_results_) {
    std::vector<std::size_t> order(k_indices.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return k_sqr_distances[a] < k_sqr_distances[b];
    });
    pcl::Indices idx(order.size());
    std::vector<float> d2(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
      idx[i] = k_indices[order[i]];
      d2[i] = k_sqr_distances[order[i]];
    }
    k_indices.swap(idx);
    k_sqr_distances.swap(d2);
  }
  return static_cast<int>(k_indices.size());
}

} // namespace mapper
} // namespace pcl_penalty_icp
