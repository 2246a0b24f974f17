// Explicit instantiations for the common point types; other types work through
// impl/penalty_icp.hpp.
#include <pcl_penalty_icp/penalty_icp.h>

namespace pcl_penalty_icp {
template class PenaltyIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>;
template class PenaltyIterativeClosestPoint<pcl::PointXYZI, pcl::PointXYZI>;
template class PenaltyIterativeClosestPoint<pcl::PointNormal, pcl::PointNormal>;
} // namespace pcl_penalty_icp
