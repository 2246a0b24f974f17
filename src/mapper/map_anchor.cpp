#include <pcl_penalty_icp/mapper/map_anchor.h>

#include <Eigen/Cholesky>

namespace pcl_penalty_icp {
namespace mapper {

bool
informationOf(const Eigen::Matrix3d& covariance, Eigen::Matrix3d& out)
{
  if (!covariance.allFinite())
    return false;
  const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
  if (llt.info() != Eigen::Success)
    return false;
  out = llt.solve(Eigen::Matrix3d::Identity());
  return out.allFinite();
}

namespace {

Eigen::Vector3d
solve(const Eigen::Matrix3d& information, const Eigen::Vector3d& weighted)
{
  return information.ldlt().solve(weighted);
}

} // namespace

MapAnchor::MapAnchor(double window)
: window_(window)
{}

void
MapAnchor::add(const Eigen::Vector3d& fix_enu,
               const Eigen::Matrix3d& covariance,
               const Eigen::Vector3d& antenna_map)
{
  Eigen::Matrix3d W;
  if (!informationOf(covariance, W) || !fix_enu.allFinite() || !antenna_map.allFinite())
    return;
  information_ += W;
  weighted_ += W * (fix_enu - antenna_map);
}

Eigen::Vector3d
MapAnchor::estimateWith(const Eigen::Vector3d& fix_enu,
                        const Eigen::Matrix3d& covariance,
                        const Eigen::Vector3d& antenna_map) const
{
  MapAnchor with = *this;
  with.add(fix_enu, covariance, antenna_map);
  return with.estimate(Eigen::Vector3d::Zero());
}

Eigen::Vector3d
MapAnchor::estimate(const Eigen::Vector3d& otherwise) const
{
  if (!(information_.trace() > 0.0))
    return otherwise;
  const Eigen::Vector3d o = solve(information_, weighted_);
  return o.allFinite() ? o : otherwise;
}

} // namespace mapper
} // namespace pcl_penalty_icp
