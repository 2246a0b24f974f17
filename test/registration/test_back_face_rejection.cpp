// PenaltyIterativeClosestPoint::setRejectBackFaces: a slab seen from its two sides. The
// target is scanned from in front of the slab, the source from behind it; both see the
// ground, a side wall and a far wall the same way. Matched to the near face, the far
// face's points pull the source back by the slab's thickness.
#include "icp_test_util.h"
#include "surfaces.h"

#include <pcl_penalty_icp/penalty_icp.h>
#include <pcl_penalty_icp/target_gaussians.h>

#include <gtest/gtest.h>

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
constexpr double kThickness = 0.4; // m: the slab, thinner than the match distance

// A square grid of points on the plane through `o` spanned by `u` and `v`.
void
addPatch(Cloud& cloud,
         const Eigen::Vector3d& o,
         const Eigen::Vector3d& u,
         const Eigen::Vector3d& v,
         double lu,
         double lv,
         double step = 0.1)
{
  for (double a = 0; a <= lu + 1e-9; a += step)
    for (double b = 0; b <= lv + 1e-9; b += step) {
      const Eigen::Vector3f p = (o + a * u + b * v).cast<float>();
      cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    }
}

// The scene as seen from sensor `s` (x = -5: in front of the slab, x = +5: behind it):
// ground z = -1, side wall y = 4, far wall x = 10, and the slab's face towards s.
Cloud::Ptr
sceneSeenFrom(double sensor_x)
{
  auto cloud = pcl::make_shared<Cloud>();
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  addPatch(*cloud, {-8, -4, -1}, X, Y, 18, 8, 0.2);
  addPatch(*cloud, {-8, 4, -1}, X, Z, 18, 3, 0.2);
  addPatch(*cloud, {10, -4, -1}, Y, Z, 8, 3);
  const double face = sensor_x < 0 ? 0.0 : kThickness;
  addPatch(*cloud, {face, -2, -1}, Y, Z, 4, 3);
  cloud->sensor_origin_ = Eigen::Vector4f(static_cast<float>(sensor_x), 0, 0, 0);
  return cloud;
}

// The registered x (truth 0) and the back faces dropped at the last iteration.
std::pair<double, std::size_t>
alongTrackError(bool reject)
{
  pcl_penalty_icp::PenaltyIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  ppi_test::configure(icp);
  icp.setMaxCorrespondenceDistance(1.0);
  icp.setCostMode(pcl_penalty_icp::CostMode::PointToGaussian);
  icp.setRejectBackFaces(reject);
  icp.setInputTarget(sceneSeenFrom(-5.0));
  icp.setInputSource(sceneSeenFrom(5.0)); // truth: identity
  Cloud out;
  icp.align(out, ppi_test::makeTransform(0, 0, 0, {0.05f, 0, 0}));
  EXPECT_TRUE(icp.hasConverged());
  return {icp.getFinalTransformation()(0, 3), icp.getTrace().back().back_faces};
}

} // namespace

TEST(BackFaceRejection, GaussiansFaceTheTargetsSensor)
{
  const Cloud::Ptr target = sceneSeenFrom(-5.0);
  pcl_penalty_icp::PointGaussians g;
  pcl_penalty_icp::computePointGaussians<pcl::PointXYZ>(target, {}, g);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < target->size(); ++i) {
    if (!g[i].valid)
      continue;
    const Eigen::Vector3f to_sensor
        = target->sensor_origin_.head<3>() - (*target)[i].getVector3fMap();
    EXPECT_GE(g[i].eigenvectors.col(0).dot(to_sensor), 0.f) << "point " << i;
    EXPECT_GT(g[i].eigenvectors.determinant(), 0.f); // still a rotation
    ++checked;
  }
  EXPECT_GT(checked, target->size() / 2);
}

TEST(BackFaceRejection, OrientLikeKeepsTheSideAndTheCovariance)
{
  pcl_penalty_icp::PointGaussian g
      = pcl_penalty_icp::gaussianFromNormal(Eigen::Vector3f(0, 0, 1), 1e-4, 1e-2);
  const Eigen::Matrix3d before = g.covariance();
  pcl_penalty_icp::orientLike(g, Eigen::Vector3f(0.1f, 0, -1));
  EXPECT_LT(g.eigenvectors.col(0).z(), -0.99f);
  EXPECT_GT(g.eigenvectors.determinant(), 0.f);
  EXPECT_TRUE(g.covariance().isApprox(before, 1e-6));
  pcl_penalty_icp::orientTowards(g, Eigen::Vector3f::Zero(), Eigen::Vector3f(0, 0, 5));
  EXPECT_GT(g.eigenvectors.col(0).z(), 0.99f);
}

TEST(BackFaceRejection, TheFarSideOfASlabNoLongerPullsTheScanBack)
{
  const auto [pulled, none] = alongTrackError(false);
  const auto [rejected, dropped] = alongTrackError(true);
  // Without: the far face (40 % of the points that constrain x) drags the scan towards
  // the near face; with: only the far wall, seen from the same side by both, sets x.
  EXPECT_LT(pulled, -0.05) << "the test scene no longer shows the bias";
  EXPECT_NEAR(rejected, 0.0, 0.005);
  EXPECT_EQ(none, 0u);
  // Most of the slab's far face (41 x 31 points; some by its edges match the ground or
  // edge Gaussians tilted by it), and nothing else.
  EXPECT_GE(dropped, 41u * 31u * 3 / 4);
  EXPECT_LE(dropped, 41u * 31u);
}

TEST(BackFaceRejection, OffByDefaultAsInPcl)
{
  pcl_penalty_icp::PenaltyIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  EXPECT_FALSE(icp.getRejectBackFaces());
}
