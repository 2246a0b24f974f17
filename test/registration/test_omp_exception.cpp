// Exceptions thrown inside the library's OpenMP regions arrive at the caller as
// exceptions (an exception leaving a region would call std::terminate).
#include <pcl_penalty_icp/correspondence_estimation_omp.h>
#include <pcl_penalty_icp/omp_exception.h>
#include <pcl_penalty_icp/target_gaussians.h>

#include <gtest/gtest.h>

#include <climits>
#include <new>
#include <stdexcept>

using namespace pcl_penalty_icp;

namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr
grid(int side)
{
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      cloud->push_back(pcl::PointXYZ(0.1f * i, 0.1f * j, 0.01f * ((i * j) % 7)));
  return cloud;
}

/// A search that fails, as a real one can (out of memory, a broken index).
class ThrowingSearch : public BatchSearch<pcl::PointXYZ>
{
public:
  explicit ThrowingSearch(CloudConstPtr cloud)
  : cloud_(std::move(cloud))
  {}
  const CloudConstPtr&
  getInputCloud() const override
  {
    return cloud_;
  }
  void
  knnSearch(const float*, std::size_t, int, std::size_t*, float*) const override
  {
    throw std::runtime_error("search failed");
  }
  int
  radiusSearch(const pcl::PointXYZ&,
               float,
               unsigned int,
               bool,
               pcl::Indices&,
               std::vector<float>&) const override
  {
    throw std::runtime_error("search failed");
  }
  bool
  expensiveQueries() const override
  {
    return true; // always the parallel path
  }

private:
  CloudConstPtr cloud_;
};

} // namespace

TEST(OmpExceptionGuard, RethrowsTheFirstExceptionAfterTheRegion)
{
  OmpExceptionGuard guard;
  std::vector<int> done(1000, 0);
#pragma omp parallel for
  for (int i = 0; i < 1000; ++i)
    guard.run([&] {
      if (i % 100 == 37)
        throw std::runtime_error("iteration failed");
      done[i] = 1;
    });
  EXPECT_TRUE(guard.failed());
  EXPECT_THROW(guard.rethrow(), std::runtime_error);
}

TEST(OmpExceptionGuard, NothingToRethrowWhenNothingThrew)
{
  OmpExceptionGuard guard;
  int sum = 0;
#pragma omp parallel for reduction(+ : sum)
  for (int i = 0; i < 100; ++i)
    guard.run([&] { sum += i; });
  EXPECT_FALSE(guard.failed());
  EXPECT_NO_THROW(guard.rethrow());
  EXPECT_EQ(sum, 4950);
}

TEST(OmpExceptions, AbsurdNeighbourCountIsBadAllocNotTerminate)
{
  // 80 x 80 = 6400 points: the parallel path. k = INT_MAX asks for terabytes per
  // block of queries.
  const auto cloud = grid(80);
  GaussianEstimationParams params;
  params.k_neighbours = INT_MAX;
  PointGaussians g;
  EXPECT_THROW(computePointGaussians<pcl::PointXYZ>(cloud, params, g), std::bad_alloc);
}

TEST(OmpExceptions, FailingSearchReachesTheCorrespondenceCaller)
{
  const auto cloud = grid(60);
  CorrespondenceEstimationOMP<pcl::PointXYZ, pcl::PointXYZ> ce;
  ce.setInputSource(cloud);
  ce.setInputTarget(cloud);
  ce.setBatchSearch(pcl::make_shared<const ThrowingSearch>(cloud));
  pcl::Correspondences got;
  EXPECT_THROW(ce.determineCorrespondences(got, 0.3), std::runtime_error);
}
