#include <pcl_penalty_icp/target_gaussians.h>

#include <Eigen/Eigenvalues>

#include <algorithm>

namespace pcl_penalty_icp {

Eigen::Matrix3d
PointGaussian::covariance() const
{
  const Eigen::Matrix3d N = eigenvectors.cast<double>();
  return N * eigenvalues.cast<double>().asDiagonal() * N.transpose();
}

PointGaussian
gaussianFromCovariance(const Eigen::Matrix3d& covariance,
                       const GaussianEstimationParams& params)
{
  PointGaussian g;
  if (!covariance.allFinite())
    return g;
  // Closed-form 3x3 decomposition (roots of the characteristic cubic, Eigen's
  // computeDirect): ~5x cheaper than the iterative QR solver, and in double its error
  // (~1e-12 relative) is far below the eigenvalue clamp below.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(0.5 * (covariance + covariance.transpose()));
  if (es.info() != Eigen::Success)
    return g;
  Eigen::Vector3d l = es.eigenvalues();
  const double floor = std::max(params.min_eigenvalue,
                                params.min_eigenvalue_ratio * std::max(l(2), 0.0));
  for (int i = 0; i < 3; ++i)
    l(i) = std::max(l(i), floor);
  g.eigenvectors = es.eigenvectors().cast<float>();
  g.eigenvalues = l.cast<float>();
  g.valid = true;
  return g;
}

PointGaussian
gaussianFromNormal(const Eigen::Vector3f& normal,
                   double normal_variance,
                   double tangent_variance)
{
  PointGaussian g;
  const float len = normal.norm();
  if (!normal.allFinite() || len < 1e-6f || !(normal_variance > 0.0)
      || !(tangent_variance >= normal_variance))
    return g; // invalid: a normal must be the least uncertain axis
  const Eigen::Vector3f n = normal / len;
  // Any orthonormal completion of n.
  const Eigen::Vector3f a
      = std::abs(n.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
  const Eigen::Vector3f t1 = n.cross(a).normalized();
  g.eigenvectors.col(0) = n;
  g.eigenvectors.col(1) = t1;
  g.eigenvectors.col(2) = n.cross(t1);
  g.eigenvalues = Eigen::Vector3d(normal_variance, tangent_variance, tangent_variance)
                      .cast<float>();
  g.valid = true;
  return g;
}

void
orientTowards(PointGaussian& g,
              const Eigen::Vector3f& p,
              const Eigen::Vector3f& viewpoint)
{
  orientLike(g, viewpoint - p);
}

void
orientLike(PointGaussian& g, const Eigen::Vector3f& normal)
{
  if (g.valid && g.eigenvectors.col(0).dot(normal) < 0.f) {
    g.eigenvectors.col(0) = -g.eigenvectors.col(0);
    g.eigenvectors.col(1) = -g.eigenvectors.col(1); // a half turn about n3
  }
}

double
medianSmallestEigenvalue(const PointGaussians& gaussians)
{
  std::vector<float> l1;
  l1.reserve(gaussians.size());
  for (const auto& g : gaussians)
    if (g.valid)
      l1.push_back(g.eigenvalues(0));
  if (l1.empty())
    return 0.0;
  auto mid = l1.begin() + l1.size() / 2;
  std::nth_element(l1.begin(), mid, l1.end());
  return *mid;
}

double
medianPlaneVariance(const PointGaussians& gaussians,
                    double planar_ratio,
                    double min_fraction)
{
  std::vector<float> planar;
  std::size_t valid = 0;
  for (const auto& g : gaussians) {
    if (!g.valid)
      continue;
    ++valid;
    if (g.eigenvalues(0) < planar_ratio * g.eigenvalues(1))
      planar.push_back(g.eigenvalues(0));
  }
  if (valid == 0)
    return 0.0;
  if (static_cast<double>(planar.size()) < min_fraction * static_cast<double>(valid))
    return medianSmallestEigenvalue(gaussians);
  auto mid = planar.begin() + planar.size() / 2;
  std::nth_element(planar.begin(), mid, planar.end());
  return *mid;
}

template void
computePointGaussians<pcl::PointXYZ>(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr&,
                                     const GaussianEstimationParams&,
                                     PointGaussians&,
                                     const Parallelism&);
template void
computePointGaussians<pcl::PointXYZI>(const pcl::PointCloud<pcl::PointXYZI>::ConstPtr&,
                                      const GaussianEstimationParams&,
                                      PointGaussians&,
                                      const Parallelism&);
template void computePointGaussians<pcl::PointNormal>(
    const pcl::PointCloud<pcl::PointNormal>::ConstPtr&,
    const GaussianEstimationParams&,
    PointGaussians&,
    const Parallelism&);

} // namespace pcl_penalty_icp
