#include <pcl_penalty_icp/mapper/scan_filter.h>

#include <pcl/common/io.h>
#include <pcl/filters/conditional_removal.h>
#include <pcl/filters/filter.h>
#include <pcl/filters/voxel_grid.h>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

/// A PCL condition for pcl::ConditionalRemoval: the point's distance to the sensor lies
/// in [min, max] (PCL's field comparisons compare one field, not the range).
class RangeCondition : public pcl::ConditionBase<pcl::PointXYZ>
{
public:
  RangeCondition(double min_range, double max_range)
  : min2_(min_range * min_range)
  , max2_(max_range * max_range)
  {}
  bool
  evaluate(const pcl::PointXYZ& p) const override
  {
    const double d2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    return d2 >= min2_ && d2 <= max2_;
  }

private:
  double min2_, max2_;
};

} // namespace

namespace {

/// Spreads the low 21 bits of v to every third bit (Morton code).
std::uint64_t
spread(std::uint64_t v)
{
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

} // namespace

void
sortByCells(pcl::PointCloud<pcl::PointXYZ>& cloud, double cell)
{
  if (cloud.size() < 2 || !(cell > 0.0))
    return;
  Eigen::Vector3f lo = cloud[0].getVector3fMap();
  for (const auto& p : cloud)
    lo = lo.cwiseMin(p.getVector3fMap());
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f c
        = (cloud[i].getVector3fMap() - lo) / static_cast<float>(cell);
    order[i] = {spread(static_cast<std::uint64_t>(c.x()))
                    | spread(static_cast<std::uint64_t>(c.y())) << 1
                    | spread(static_cast<std::uint64_t>(c.z())) << 2,
                static_cast<std::uint32_t>(i)};
  }
  std::sort(order.begin(), order.end()); // ties by index: deterministic
  pcl::PointCloud<pcl::PointXYZ> sorted;
  sorted.resize(cloud.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    sorted[i] = cloud[order[i].second];
  cloud.swap(sorted);
}

FilteredScan
filterScan(const pcl::PointCloud<pcl::PointXYZI>::ConstPtr& scan,
           const ScanConfig& config,
           const IcpConfig& icp)
{
  FilteredScan out;
  out.full = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  out.voxel = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  if (!scan || scan->empty())
    return out;
  out.raw_points = scan->size();
  auto xyz = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::copyPointCloud(*scan, *xyz);
  xyz->is_dense = false; // make removeNaNFromPointCloud look at every point
  pcl::Indices kept;
  pcl::removeNaNFromPointCloud(*xyz, *xyz, kept); // NaN and inf coordinates
  out.non_finite = out.raw_points - xyz->size();
  if (xyz->empty())
    return out;

  pcl::ConditionalRemoval<pcl::PointXYZ> crop;
  crop.setCondition(
      pcl::make_shared<RangeCondition>(config.min_range, config.max_range));
  crop.setInputCloud(xyz);
  crop.filter(*out.full);
  if (!out.full->empty()) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    const float leaf = static_cast<float>(config.voxel_leaf);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setInputCloud(out.full);
    grid.filter(*out.voxel);
    sortByCells(*out.voxel, 2.0 * icp.max_correspondence_distance);
  }
  return out;
}

} // namespace mapper
} // namespace pcl_penalty_icp
