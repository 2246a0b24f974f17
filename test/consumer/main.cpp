// Downstream use of the installed package: the explicitly instantiated PointXYZ and a
// point type instantiated here through impl/*.hpp (PointXYZRGB).
#include <pcl_penalty_icp/penalty.h>
#include <pcl_penalty_icp/penalty_icp.h>
#include <pcl_penalty_icp/transformation_estimation_point_to_gaussian.h>

#include <pcl/common/transforms.h>

#include <cmath>
#include <cstdio>

template <typename P>
bool
run()
{
  auto target = pcl::make_shared<pcl::PointCloud<P>>();
  for (double x = -5; x <= 5; x += 0.2)
    for (double y = -5; y <= 5; y += 0.2) {
      P p;
      p.x = static_cast<float>(x);
      p.y = static_cast<float>(y);
      p.z = static_cast<float>(0.3 * std::sin(x) * std::cos(y) + 0.02 * x * y);
      target->push_back(p);
    }
  Eigen::Affine3f T = Eigen::Translation3f(0.1f, -0.05f, 0.02f)
                      * Eigen::AngleAxisf(0.03f, Eigen::Vector3f::UnitZ());
  auto source = pcl::make_shared<pcl::PointCloud<P>>();
  pcl::transformPointCloud(*target, *source, T.inverse());
  // Drop-in for pcl::IterativeClosestPoint<P, P>.
  pcl_penalty_icp::PenaltyIterativeClosestPoint<P, P> icp;
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaxCorrespondenceDistance(0.5);
  icp.setMaximumIterations(30);
  icp.setPenalties({pcl_penalty_icp::makeGnssPenalty(
      T.translation().cast<double>(), 1e-4 * Eigen::Matrix3d::Identity())});
  pcl::PointCloud<P> out;
  icp.align(out);
  const float err = (icp.getFinalTransformation() - T.matrix()).cwiseAbs().maxCoeff();
  std::printf("%s: converged %d, max matrix error %g\n",
              icp.getClassName().c_str(),
              icp.hasConverged(),
              err);
  return icp.hasConverged() && err < 1e-3f;
}

int
main()
{
  const bool a = run<pcl::PointXYZ>();
  const bool b = run<pcl::PointXYZRGB>();
  return (a && b) ? 0 : 1;
}
