// The mapper's outputs in ENU: the trajectory and the map, moved from the map frame by
// the map anchor's offset, and with PriorConfig::output_drift scan by scan by the
// filter's estimate of the map's drift (the same offset for a scan's pose and for the
// map points it inserted, so the two outputs agree).
#include <pcl_penalty_icp/mapper/mapper.h>

#include <pcl/common/transforms.h>

namespace pcl_penalty_icp {
namespace mapper {

std::vector<Eigen::Vector3d>
Mapper::outputOffsets() const
{
  if (output_drift_ == OutputDrift::Smoothed)
    return smoothDrift(drift_);
  std::vector<Eigen::Vector3d> o;
  o.reserve(drift_.size());
  for (const DriftEstimate& d : drift_)
    o.push_back(d.offset);
  return o;
}

MapAlignmentFit
Mapper::outputAlignment() const
{
  MapAlignmentFit fit;
  if (output_drift_ == OutputDrift::Rigid) {
    if (alignment_fitted_ != alignment_pairs_.size()) {
      alignment_ = fitMapAlignment(alignment_pairs_,
                                   alignment_yaw_sigma_,
                                   alignment_.pairs > 0
                                       ? alignment_.yaw
                                       : std::numeric_limits<double>::quiet_NaN());
      alignment_fitted_ = alignment_pairs_.size();
    }
    fit = alignment_;
  }
  if (fit.pairs == 0)
    fit.T_enu_map = Eigen::Translation3d(map_offset_);
  return fit;
}

const std::vector<io::StampedPose>&
Mapper::trajectory() const
{
  if (output_drift_ == OutputDrift::None)
    return trajectory_;
  if (output_drift_ == OutputDrift::Rigid) {
    if (output_poses_ != trajectory_.size()
        || output_trajectory_.size() != output_poses_) {
      // trajectory_ holds T_map moved by the anchor's offset: T_enu = A T_map.
      const Eigen::Isometry3d A = outputAlignment().T_enu_map;
      output_trajectory_ = trajectory_;
      for (auto& p : output_trajectory_) {
        p.pose.translation() -= map_offset_;
        p.pose = A * p.pose;
      }
      output_poses_ = trajectory_.size();
    }
    return output_trajectory_;
  }
  if (output_drift_ == OutputDrift::Filtered) {
    // A scan's filtered offset never changes: only the poses added since are moved
    // (callers such as bench_mapper read the trajectory after every scan).
    for (std::size_t k = output_trajectory_.size();
         k < trajectory_.size() && k < drift_.size();
         ++k) {
      output_trajectory_.push_back(trajectory_[k]);
      output_trajectory_.back().pose.translation() += drift_[k].offset - map_offset_;
    }
    return output_trajectory_;
  }
  if (output_poses_ != trajectory_.size()
      || output_trajectory_.size() != output_poses_) {
    const std::vector<Eigen::Vector3d> o = outputOffsets();
    output_trajectory_ = trajectory_;
    // trajectory_ holds T_map + the anchor's offset (both move together): replace
    // that offset by the scan's.
    for (std::size_t k = 0; k < output_trajectory_.size() && k < o.size(); ++k)
      output_trajectory_[k].pose.translation() += o[k] - map_offset_;
    output_poses_ = trajectory_.size();
  }
  return output_trajectory_;
}

namespace {

void
transformInPlace(pcl::PointCloud<pcl::PointXYZ>& cloud, const Eigen::Affine3f& A)
{
  pcl::transformPointCloud(cloud, cloud, A);
}

void
transformInPlace(pcl::PointCloud<pcl::PointNormal>& cloud, const Eigen::Affine3f& A)
{
  pcl::transformPointCloudWithNormals(cloud, cloud, A);
}

} // namespace

template <typename Cloud>
void
Mapper::toEnu(Cloud& cloud) const
{
  if (output_drift_ == OutputDrift::None) {
    const Eigen::Vector3f o = map_offset_.cast<float>();
    if (!o.isZero(0.0f))
      for (auto& p : cloud)
        p.getVector3fMap() += o;
    return;
  }
  if (output_drift_ == OutputDrift::Rigid) {
    const Eigen::Affine3f A(outputAlignment().T_enu_map.matrix().cast<float>());
    transformInPlace(cloud, A);
    return;
  }
  // Map points are numbered in insertion order: scan k inserted
  // [first_point_[k], first_point_[k + 1]).
  const std::vector<Eigen::Vector3d> o = outputOffsets();
  std::size_t k = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    while (k + 1 < first_point_.size() && first_point_[k + 1] <= i)
      ++k;
    cloud[i].getVector3fMap() += (k < o.size() ? o[k] : map_offset_).cast<float>();
  }
}

pcl::PointCloud<pcl::PointNormal>::Ptr
Mapper::mapCloud() const
{
  auto cloud = map_->pointsWithNormals(); // toEnu turns the normals with `rigid`
  toEnu(*cloud);
  return cloud;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr
Mapper::mapPoints() const
{
  auto cloud = map_->points();
  toEnu(*cloud);
  return cloud;
}

} // namespace mapper
} // namespace pcl_penalty_icp
