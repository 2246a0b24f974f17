// Exact ray casting and distances on analytic cases: plane, cylinder, capsule, box.
#include <pcl_penalty_icp/sim/primitives.h>
#include <pcl_penalty_icp/sim/random.h>
#include <pcl_penalty_icp/sim/terrain.h>
#include <pcl_penalty_icp/sim/world.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace pcl_penalty_icp::sim;

namespace {

Ray
makeRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d)
{
  Ray r;
  r.origin = o;
  r.direction = d.normalized();
  return r;
}

} // namespace

TEST(SimGeometry, RayHitsFlatTerrainWhereThePlaneIs)
{
  const World world(Terrain::flat(-50, -50, 1.0, 100, 100, 2.0), {}, {}, {});
  Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d o(rng.uniform(-10, 10), rng.uniform(-10, 10), 3.5);
    const Eigen::Vector3d d(
        rng.uniform(-1, 1), rng.uniform(-1, 1), -rng.uniform(0.05, 1));
    const Ray r = makeRay(o, d);
    const RayHit hit = world.castRay(r, 1000.0);
    // Analytic: t = (z_plane - o_z) / d_z (only when the hit lies on the grid).
    const double t = (2.0 - o.z()) / r.direction.z();
    const Eigen::Vector3d p = o + t * r.direction;
    if (std::abs(p.x()) >= 49.9 || std::abs(p.y()) >= 49.9) {
      EXPECT_FALSE(hit.hit);
      continue;
    }
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(hit.range, t, 1e-9);
    EXPECT_NEAR(hit.point.z(), 2.0, 1e-9);
    EXPECT_NEAR(hit.normal.z(), 1.0, 1e-12);
    EXPECT_EQ(hit.material, Material::Snow);
  }
  // Upward and horizontal rays above the plane never hit it.
  EXPECT_FALSE(world.castRay(makeRay({0, 0, 3}, {0.3, 0.1, 1}), 1000.0).hit);
  EXPECT_FALSE(world.castRay(makeRay({0, 0, 3}, {1, 0.2, 0}), 1000.0).hit);
}

TEST(SimGeometry, SlopedTerrainIsExact)
{
  // z = 0.2 x + 0.1 y is represented exactly by the triangles.
  const Terrain t(
      -20, -20, 1.0, 40, 40, [](double x, double y) { return 0.2 * x + 0.1 * y; });
  EXPECT_NEAR(t.height(3.3, -4.7), 0.2 * 3.3 - 0.47, 1e-12);
  const World world(t, {}, {}, {});
  const Ray r = makeRay({0, 0, 5}, {1, 0.5, -1});
  const RayHit hit = world.castRay(r, 100.0);
  ASSERT_TRUE(hit.hit);
  // o + s d on the plane: 5 - s dz' = 0.2 s dx' + 0.1 s dy'.
  const Eigen::Vector3d d = r.direction;
  const double s = 5.0 / (0.2 * d.x() + 0.1 * d.y() - d.z());
  EXPECT_NEAR(hit.range, s, 1e-9);
  EXPECT_NEAR(hit.normal.dot(Eigen::Vector3d(-0.2, -0.1, 1).normalized()), 1.0, 1e-12);
}

TEST(SimGeometry, RayHitsCylinderAtTheAnalyticRange)
{
  VerticalCylinder c;
  c.center = Eigen::Vector2d(10.0, 0.0);
  c.radius = 0.25;
  c.z0 = -1.0;
  c.z1 = 10.0;
  // Horizontal ray along x through the axis: hits at 10 - r.
  Eigen::Vector3d n;
  EXPECT_NEAR(intersect(makeRay({0, 0, 1}, {1, 0, 0}), c, 0.0, 100.0, &n), 9.75, 1e-12);
  EXPECT_NEAR(n.x(), -1.0, 1e-12);
  // Offset by y = 0.15: hits at 10 - sqrt(r^2 - 0.15^2) = 9.8.
  EXPECT_NEAR(intersect(makeRay({0, 0.15, 1}, {1, 0, 0}), c, 0.0, 100.0), 9.8, 1e-12);
  // Tangent-missing ray and ray above the top.
  EXPECT_LT(intersect(makeRay({0, 0.26, 1}, {1, 0, 0}), c, 0.0, 100.0), 0.0);
  EXPECT_LT(intersect(makeRay({0, 0, 11}, {1, 0, 0}), c, 0.0, 100.0), 0.0);
  // Oblique ray: x = 10 - r at t where 10 - r = t cos(a).
  const double a = 0.3;
  const Ray r = makeRay({0, 0, 0}, {std::cos(a), 0, std::sin(a)});
  EXPECT_NEAR(intersect(r, c, 0.0, 100.0), 9.75 / std::cos(a), 1e-9);
  // Through the world (grid traversal) the same.
  const World world(Terrain::flat(-5, -20, 1.0, 40, 40, -2.0), {c}, {}, {});
  const RayHit hit = world.castRay(makeRay({0, 0.15, 1}, {1, 0, 0}), 100.0);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.range, 9.8, 1e-12);
  EXPECT_EQ(hit.material, Material::Bark);
  EXPECT_NEAR(distance(Eigen::Vector3d(12, 0, 3), c), 1.75, 1e-12);
  EXPECT_NEAR(distance(Eigen::Vector3d(10, 0, 13), c), std::hypot(0.25, 3.0), 1e-12);
}

TEST(SimGeometry, CapsuleBodyAndCaps)
{
  Capsule c;
  c.a = Eigen::Vector3d(5, -1, 0);
  c.b = Eigen::Vector3d(5, 1, 0);
  c.radius = 0.1;
  // Body: ray along x at y = 0 hits at 4.9.
  EXPECT_NEAR(intersect(makeRay({0, 0, 0}, {1, 0, 0}), c, 0.0, 100.0), 4.9, 1e-12);
  // Cap: ray along y hits the sphere at a: y = -1.1.
  EXPECT_NEAR(intersect(makeRay({5, -3, 0}, {0, 1, 0}), c, 0.0, 100.0), 1.9, 1e-12);
  // Beside the cap (y = 1.05, z offset 0.09): sphere b, analytic.
  const double dz = 0.05, dy = 0.05;
  const double expected = 5.0 - std::sqrt(0.01 - dz * dz - dy * dy);
  EXPECT_NEAR(
      intersect(makeRay({0, 1.05, 0.05}, {1, 0, 0}), c, 0.0, 100.0), expected, 1e-12);
  // Miss and origin inside.
  EXPECT_LT(intersect(makeRay({0, 0, 0.2}, {1, 0, 0}), c, 0.0, 100.0), 0.0);
  EXPECT_LT(intersect(makeRay({5, 0, 0}, {1, 0, 0}), c, 0.0, 100.0), 0.0);
  // Behind the origin.
  EXPECT_LT(intersect(makeRay({10, 0, 0}, {1, 0, 0}), c, 0.0, 100.0), 0.0);
  EXPECT_NEAR(distance(Eigen::Vector3d(5, 0, 1), c), 0.9, 1e-12);
  EXPECT_NEAR(distance(Eigen::Vector3d(5, 3, 0), c), 1.9, 1e-12);
}

TEST(SimGeometry, RotatedBox)
{
  OrientedBox b;
  b.center = Eigen::Vector3d(20, 0, 2);
  b.half_extent = Eigen::Vector3d(3, 2, 2);
  b.yaw = M_PI / 2; // long side along y now
  Eigen::Vector3d n;
  EXPECT_NEAR(intersect(makeRay({0, 0, 1}, {1, 0, 0}), b, 0.0, 100.0, &n), 18.0, 1e-12);
  EXPECT_NEAR(n.x(), -1.0, 1e-12);
  EXPECT_NEAR(
      intersect(makeRay({20, -10, 1}, {0, 1, 0}), b, 0.0, 100.0, &n), 7.0, 1e-12);
  EXPECT_NEAR(n.y(), -1.0, 1e-12);
  EXPECT_LT(intersect(makeRay({0, 0, 5}, {1, 0, 0}), b, 0.0, 100.0), 0.0);
  EXPECT_NEAR(distance(Eigen::Vector3d(20, 0, 7), b), 3.0, 1e-12);
  EXPECT_NEAR(distance(Eigen::Vector3d(20, 0, 2), b), 2.0, 1e-12); // inside
}

TEST(SimGeometry, TriangleDistance)
{
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_NEAR(distanceToTriangle({0.2, 0.2, 0.5}, a, b, c), 0.5, 1e-12);
  EXPECT_NEAR(distanceToTriangle({2, 0, 0}, a, b, c), 1.0, 1e-12);
  EXPECT_NEAR(distanceToTriangle({1, 1, 0}, a, b, c), std::sqrt(0.5), 1e-12);
}
