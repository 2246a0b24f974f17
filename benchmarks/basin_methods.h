// bench_basin's registration pairs, options and the methods it compares, each method
// set up once per pair behind one Aligner signature.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace bench_basin {

using P = pcl::PointXYZ;
using PN = pcl::PointNormal;
using Cloud = pcl::PointCloud<P>;

struct Pair
{
  std::string name;
  Cloud::Ptr source, target;
  Eigen::Matrix4f T_ref; ///< T_target_source
};

struct Options
{
  std::vector<double> translations{0.0, 0.5, 1.0, 2.0};
  std::vector<double> rotations{0.0, 5.0, 10.0, 20.0};
  int trials = 3;
  int forest_pairs = 1;
  std::vector<std::string> methods; // empty: all
  std::string csv = "bench_basin.csv";
  std::string data = PPI_SHARED_DATA_DIR;
  double max_error_m = 0.15, max_error_deg = 1.0;
  bool outdoor = true;
  double max_correspondence = 2.0;
  int iterations = 50;
};

/// Aligns from a guess and returns the final T_target_source.
using Aligner = std::function<Eigen::Matrix4f(const Eigen::Matrix4f& guess)>;

/// The methods, each prepared once per pair (targets, normals, covariances reused);
/// only those whose name contains one of opt.methods when it is not empty.
std::vector<std::pair<std::string, Aligner>> makeMethods(const Pair& pair,
                                                         const Options& opt);

} // namespace bench_basin
