#include "basin_methods.h"

#include <pcl_penalty_icp/penalty_icp.h>

#include <pcl/features/normal_3d_omp.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include <memory>

namespace bench_basin {

namespace {

namespace ppi = pcl_penalty_icp;

pcl::PointCloud<PN>::Ptr
withNormals(const Cloud::Ptr& in)
{
  pcl::NormalEstimationOMP<P, PN> ne;
  ne.setInputCloud(in);
  ne.setKSearch(20);
  auto out = pcl::make_shared<pcl::PointCloud<PN>>();
  ne.compute(*out);
  for (std::size_t i = 0; i < in->size(); ++i)
    (*out)[i].getVector3fMap() = (*in)[i].getVector3fMap();
  return out;
}
} // namespace

std::vector<std::pair<std::string, Aligner>>
makeMethods(const Pair& pair, const Options& opt)
{
  std::vector<std::pair<std::string, Aligner>> m;
  const double d = opt.max_correspondence;
  const int it = opt.iterations;
  using ppi::CostMode;
  for (auto [mode, label] :
       {std::pair{CostMode::PointToPlane, "penalty_icp plane"},
        std::pair{CostMode::PointToGaussian, "penalty_icp gaussian"},
        std::pair{CostMode::GaussianToGaussian, "penalty_icp g2g"}}) {
    auto icp = std::make_shared<ppi::PenaltyIterativeClosestPoint<P, P>>();
    icp->setCostMode(mode);
    icp->setMaxCorrespondenceDistance(d);
    icp->setMaximumIterations(it);
    icp->setTransformationEpsilon(1e-8);
    icp->setInputSource(pair.source);
    icp->setInputTarget(pair.target);
    m.emplace_back(label, [icp](const Eigen::Matrix4f& g) {
      Cloud o;
      icp->align(o, g);
      return icp->getFinalTransformation();
    });
  }
  {
    auto icp = std::make_shared<pcl::IterativeClosestPoint<P, P>>();
    icp->setMaxCorrespondenceDistance(d);
    icp->setMaximumIterations(it);
    icp->setTransformationEpsilon(1e-8);
    icp->setInputSource(pair.source);
    icp->setInputTarget(pair.target);
    m.emplace_back("pcl::IterativeClosestPoint", [icp](const Eigen::Matrix4f& g) {
      Cloud o;
      icp->align(o, g);
      return icp->getFinalTransformation();
    });
  }
  {
    auto icp = std::make_shared<pcl::IterativeClosestPointWithNormals<PN, PN>>();
    icp->setMaxCorrespondenceDistance(d);
    icp->setMaximumIterations(it);
    icp->setTransformationEpsilon(1e-8);
    icp->setInputSource(withNormals(pair.source));
    icp->setInputTarget(withNormals(pair.target));
    m.emplace_back("pcl::IterativeClosestPointWithNormals",
                   [icp](const Eigen::Matrix4f& g) {
                     pcl::PointCloud<PN> o;
                     icp->align(o, g);
                     return icp->getFinalTransformation();
                   });
  }
  {
    auto icp = std::make_shared<pcl::GeneralizedIterativeClosestPoint<P, P>>();
    icp->setMaxCorrespondenceDistance(d);
    icp->setMaximumIterations(it);
    icp->setTransformationEpsilon(1e-8);
    icp->setInputSource(pair.source);
    icp->setInputTarget(pair.target);
    m.emplace_back("pcl::GeneralizedIterativeClosestPoint",
                   [icp](const Eigen::Matrix4f& g) {
                     Cloud o;
                     icp->align(o, g);
                     return icp->getFinalTransformation();
                   });
  }
  {
    auto ndt = std::make_shared<pcl::NormalDistributionsTransform<P, P>>();
    ndt->setResolution(1.0f);
    ndt->setStepSize(0.1);
    ndt->setMaximumIterations(it);
    ndt->setTransformationEpsilon(1e-4);
    ndt->setInputSource(pair.source);
    ndt->setInputTarget(pair.target);
    m.emplace_back("pcl::NormalDistributionsTransform",
                   [ndt](const Eigen::Matrix4f& g) {
                     Cloud o;
                     ndt->align(o, g);
                     return ndt->getFinalTransformation();
                   });
  }
  if (opt.methods.empty())
    return m;
  std::vector<std::pair<std::string, Aligner>> keep;
  for (auto& e : m)
    for (const auto& want : opt.methods)
      if (e.first.find(want) != std::string::npos) {
        keep.push_back(e);
        break;
      }
  return keep;
}
} // namespace bench_basin
