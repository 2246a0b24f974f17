// The generated world: determinism, grid ray casting = brute force, exact distances.
#include <pcl_penalty_icp/sim/random.h>
#include <pcl_penalty_icp/sim/simulation_config.h>
#include <pcl_penalty_icp/sim/world_generator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

using namespace pcl_penalty_icp::sim;

namespace {

template <typename T>
bool
sameBytes(const std::vector<T>& a, const std::vector<T>& b)
{
  return a.size() == b.size()
         && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// VerticalCylinder has padding (aligned Vector2d): compare fields.
bool
sameTrunks(const std::vector<VerticalCylinder>& a,
           const std::vector<VerticalCylinder>& b)
{
  if (a.size() != b.size())
    return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].center != b[k].center || a[k].z0 != b[k].z0 || a[k].z1 != b[k].z1
        || a[k].radius != b[k].radius)
      return false;
  return true;
}

struct MiniWorld : public ::testing::Test
{
  static void
  SetUpTestSuite()
  {
    config = new SimulationConfig(presetConfig("mini"));
    route = new Route(config->route);
    world = new World(generateWorld(config->world, *route, 1));
  }
  static void
  TearDownTestSuite()
  {
    delete world;
    delete route;
    delete config;
  }
  static SimulationConfig* config;
  static Route* route;
  static World* world;
};
SimulationConfig* MiniWorld::config = nullptr;
Route* MiniWorld::route = nullptr;
World* MiniWorld::world = nullptr;

double
bruteDistance(const World& w, const Eigen::Vector3d& p)
{
  double best = std::numeric_limits<double>::infinity();
  const Terrain& t = w.terrain();
  for (int j = 0; j < t.ny(); ++j)
    for (int i = 0; i < t.nx(); ++i)
      best = std::min(best, t.distanceToCell(p, i, j));
  for (const auto& c : w.trunks())
    best = std::min(best, distance(p, c));
  for (const auto& c : w.capsules())
    best = std::min(best, distance(p, c));
  for (const auto& b : w.boxes())
    best = std::min(best, distance(p, b));
  return best;
}

} // namespace

TEST_F(MiniWorld, HasAllIngredients)
{
  EXPECT_GT(world->trees().size(), 300u);
  EXPECT_GT(world->capsules().size(), 20 * world->trees().size());
  EXPECT_EQ(world->boxes().size(), 2u);
  // Trunks radius 5-25 cm, trees 5-18 m.
  for (const Tree& t : world->trees()) {
    EXPECT_GE(t.trunk_radius, 0.05);
    EXPECT_LE(t.trunk_radius, 0.25);
    EXPECT_GE(t.height, 5.0);
    EXPECT_LE(t.height, 18.0);
  }
  // Dense legs are denser than the open shore: count trunks within 15 m of the
  // middle of each leg.
  auto around = [&](int leg) {
    const RouteSample s = route->at(0.5 * (route->legStart(leg) + route->legEnd(leg)));
    int n = 0;
    for (const Tree& t : world->trees())
      n += (t.position - s.xy).norm() < 15.0;
    return n;
  };
  EXPECT_GT(around(2), 5 * std::max(1, around(0)));
  // No trunk on the trail.
  for (const Tree& t : world->trees()) {
    double d = 1e9;
    int leg = 0;
    for (const auto& s : route->samples())
      if ((s.xy - t.position).norm() < d) {
        d = (s.xy - t.position).norm();
        leg = s.leg;
      }
    EXPECT_GE(d, config->route[leg].clearing_half_width_m - 0.3);
  }
}

TEST_F(MiniWorld, SameSeedSameWorldDifferentSeedDifferentWorld)
{
  const World again = generateWorld(config->world, *route, 1);
  EXPECT_TRUE(sameTrunks(again.trunks(), world->trunks()));
  EXPECT_TRUE(sameBytes(again.capsules(), world->capsules()));
  EXPECT_TRUE(sameBytes(again.boxes(), world->boxes()));
  const World other = generateWorld(config->world, *route, 2);
  EXPECT_FALSE(sameTrunks(other.trunks(), world->trunks()));
  EXPECT_FALSE(sameBytes(other.capsules(), world->capsules()));
  EXPECT_NE(other.terrain().vertexHeight(10, 10),
            world->terrain().vertexHeight(10, 10));
}

TEST_F(MiniWorld, GridRayCastingEqualsBruteForce)
{
  Rng rng(subSeed(5, Stream::Test));
  int hits = 0;
  for (int k = 0; k < 150; ++k) {
    const RouteSample s = route->at(rng.uniform(0.0, route->length()));
    Ray r;
    r.origin = Eigen::Vector3d(
        s.xy.x(), s.xy.y(), world->terrain().height(s.xy.x(), s.xy.y()) + 1.4);
    const double az = rng.uniform(0, 2 * M_PI), el = rng.uniform(-0.6, 0.6);
    r.direction = Eigen::Vector3d(
        std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const RayHit fast = world->castRay(r, 150.0);
    const RayHit slow = world->castRayBruteForce(r, 150.0);
    ASSERT_EQ(fast.hit, slow.hit) << "ray " << k;
    if (fast.hit) {
      ++hits;
      EXPECT_NEAR(fast.range, slow.range, 1e-9) << "ray " << k;
      EXPECT_EQ(fast.material, slow.material)
          << "ray " << k << " range " << fast.range << " vs " << slow.range << " at "
          << fast.point.transpose() << " / " << slow.point.transpose();
      // The hit lies on a true surface.
      EXPECT_LT(world->distanceToSurface(fast.point), 1e-6);
    }
  }
  EXPECT_GT(hits, 100);
}

TEST_F(MiniWorld, DistanceToSurfaceIsExact)
{
  Rng rng(subSeed(6, Stream::Test));
  for (int k = 0; k < 40; ++k) {
    const RouteSample s = route->at(rng.uniform(0.0, route->length()));
    const Eigen::Vector3d p(s.xy.x() + rng.uniform(-8, 8),
                            s.xy.y() + rng.uniform(-8, 8),
                            world->terrain().height(s.xy.x(), s.xy.y())
                                + rng.uniform(-0.5, 12.0));
    EXPECT_NEAR(world->distanceToSurface(p), bruteDistance(*world, p), 1e-12);
  }
}

TEST_F(MiniWorld, SkyOcclusionIsHigherUnderCanopy)
{
  auto occ = [&](int leg) {
    double sum = 0.0;
    int n = 0;
    for (double s = route->legStart(leg); s < route->legEnd(leg); s += 2.0, ++n) {
      const RouteSample rs = route->at(s);
      sum += world->skyOcclusion(Eigen::Vector3d(
          rs.xy.x(), rs.xy.y(), world->terrain().height(rs.xy.x(), rs.xy.y()) + 2.0));
    }
    return sum / n;
  };
  const double open = occ(0), dense = occ(3);
  EXPECT_LT(open, 0.2);
  EXPECT_GT(dense, 0.4);
}
