// Explicit instantiations for the common point types; other types work through
// impl/transformation_estimation_point_to_gaussian.hpp.
#include <pcl_penalty_icp/transformation_estimation_point_to_gaussian.h>

namespace pcl_penalty_icp {
template class TransformationEstimationPointToGaussian<pcl::PointXYZ, pcl::PointXYZ>;
template class TransformationEstimationPointToGaussian<pcl::PointXYZI, pcl::PointXYZI>;
template class TransformationEstimationPointToGaussian<pcl::PointNormal,
                                                       pcl::PointNormal>;
} // namespace pcl_penalty_icp
