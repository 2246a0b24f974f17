// Map crispness and surface-distance metrics on hand-made maps with known answers.
#include <pcl_penalty_icp/eval/map_metrics.h>

#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

namespace eval = pcl_penalty_icp::eval;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

/// A 10 x 10 m grid at `step` on the plane z = z0, with Gaussian noise along z.
Cloud
plane(double step, double z0, double noise_sd, unsigned seed = 1)
{
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0.0f, static_cast<float>(noise_sd));
  Cloud c;
  for (double x = 0; x < 10.0; x += step)
    for (double y = 0; y < 10.0; y += step)
      c.push_back(
          pcl::PointXYZ(static_cast<float>(x),
                        static_cast<float>(y),
                        static_cast<float>(z0) + (noise_sd > 0 ? n(rng) : 0.0f)));
  return c;
}

} // namespace

TEST(MapMetrics, PerfectPlaneHasZeroThickness)
{
  const Cloud map = plane(0.1, 0.0, 0.0);
  const auto s = eval::planeThickness(map, 0.5, 0, eval::PlanarityParams{});
  EXPECT_EQ(s.evaluated, map.size());
  EXPECT_EQ(s.planar, map.size());
  EXPECT_LT(s.mean_thickness, 1e-6);
  EXPECT_LT(eval::meanPlaneThickness(map, 0.5), 1e-6);
}

TEST(MapMetrics, NoisyPlaneThicknessIsItsNoise)
{
  const Cloud map = plane(0.05, 0.0, 0.02);
  EXPECT_NEAR(eval::meanPlaneThickness(map, 0.5, 4000), 0.02, 0.003);
}

TEST(MapMetrics, DoubledMapWithTenCentimetreOffsetIsLessCrisp)
{
  const Cloud single = plane(0.1, 0.0, 0.01, 1);
  Cloud doubled = single;
  doubled += plane(0.1, 0.10, 0.01, 2); // the same surface seen 10 cm higher
  const double t1 = eval::meanPlaneThickness(single, 0.5);
  const double t2 = eval::meanPlaneThickness(doubled, 0.5);
  EXPECT_NEAR(t1, 0.01, 0.002);
  EXPECT_NEAR(
      t2, std::sqrt(0.05 * 0.05 + 0.01 * 0.01), 0.006); // two sheets 10 cm apart
  EXPECT_GT(t2, 3.0 * t1);
  const double h1 = eval::meanMapEntropy(single, 0.5);
  const double h2 = eval::meanMapEntropy(doubled, 0.5);
  ASSERT_TRUE(std::isfinite(h1));
  EXPECT_GT(h2, h1 + 1.0); // ln(5) ~ 1.6 nats from the thickness alone
}

TEST(MapMetrics, EntropyOfAPlaneMatchesItsCovariance)
{
  // Uniform grid in a disc of radius r: variance r^2/4 in x and y; noise sd in z.
  const double r = 0.5, sd = 0.01;
  const Cloud map = plane(0.02, 0.0, sd);
  const double expected = 0.5
                          * std::log(std::pow(2 * M_PI * std::exp(1.0), 3) * (r * r / 4)
                                     * (r * r / 4) * sd * sd);
  // Border points (~19% of a 10 x 10 m map within r of its edge) have half
  // neighbourhoods and a slightly lower entropy; the tolerance covers them.
  EXPECT_NEAR(eval::meanMapEntropy(map, r, 2000), expected, 0.15);
}

TEST(MapMetrics, SamplingKeepsTheAnswer)
{
  const Cloud map = plane(0.05, 0.0, 0.02);
  const double all = eval::meanPlaneThickness(map, 0.5);
  const double some = eval::meanPlaneThickness(map, 0.5, 2000);
  EXPECT_NEAR(some, all, 0.002);
  const auto s = eval::planeThickness(map, 0.5, 2000, eval::PlanarityParams{});
  EXPECT_EQ(s.evaluated, 2000u);
}

TEST(MapMetrics, LineIsNotPlanarAndSparseIsSkipped)
{
  Cloud line;
  for (int i = 0; i < 200; ++i)
    line.push_back(pcl::PointXYZ(0.05f * i, 0.0f, 0.0f));
  const auto s = eval::planeThickness(line, 0.5, 0, eval::PlanarityParams{});
  EXPECT_EQ(s.planar, 0u);
  EXPECT_TRUE(std::isnan(s.mean_thickness));
  Cloud sparse;
  for (int i = 0; i < 20; ++i)
    sparse.push_back(pcl::PointXYZ(10.0f * i, 0.0f, 0.0f));
  EXPECT_TRUE(std::isnan(eval::meanMapEntropy(sparse, 0.5)));
  EXPECT_TRUE(std::isnan(eval::meanMapEntropy(Cloud{}, 0.5)));
}

TEST(MapMetrics, SurfaceDistanceOfAnOffsetPlane)
{
  // True surface z = 0; map points at |z| = 0.03 and 0.2 in equal numbers, plus a NaN.
  Cloud map = plane(0.5, 0.03, 0.0);
  const std::size_t half = map.size();
  map += plane(0.5, -0.2, 0.0);
  map.push_back(pcl::PointXYZ(NAN, 0, 0));
  const auto s = eval::surfaceDistance(
      map, [](const Eigen::Vector3d& p) { return std::abs(p.z()); });
  EXPECT_EQ(s.count, 2 * half);
  EXPECT_NEAR(s.mean, 0.115, 1e-6);
  EXPECT_NEAR(s.rmse, std::sqrt((0.03 * 0.03 + 0.2 * 0.2) / 2), 1e-6);
  EXPECT_NEAR(s.max, 0.2, 1e-6);
  EXPECT_NEAR(s.p95, 0.2, 1e-6);
  EXPECT_NEAR(s.within_5cm, 0.5, 1e-9);
  EXPECT_NEAR(s.within_10cm, 0.5, 1e-9);
  EXPECT_EQ(eval::surfaceDistance(
                map, [](const Eigen::Vector3d&) { return 0.0; }, 10)
                .count,
            10u);
}

TEST(MapMetrics, LoadsPcdMapsAndRejectsOtherFiles)
{
  const auto dir = std::filesystem::temp_directory_path() / "ppi_test_map_metrics";
  std::filesystem::create_directories(dir);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (int i = 0; i < 10; ++i) {
    pcl::PointXYZI p;
    p.x = i;
    p.y = 2.0f * i;
    p.z = 1.0f;
    p.intensity = 7.0f;
    cloud.push_back(p);
  }
  const std::string path = (dir / "map.pcd").string();
  ASSERT_EQ(pcl::io::savePCDFileBinary(path, cloud), 0);
  const auto loaded = eval::loadMapCloud(path);
  ASSERT_EQ(loaded->size(), 10u);
  EXPECT_FLOAT_EQ((*loaded)[3].y, 6.0f);
  EXPECT_THROW(eval::loadMapCloud((dir / "missing.pcd").string()), std::runtime_error);
  EXPECT_THROW(eval::loadMapCloud((dir / "map.txt").string()), std::runtime_error);
  std::filesystem::remove_all(dir);
}
