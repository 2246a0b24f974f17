// penalty_icp_pair: aligns a source PCD to a target PCD with
// PenaltyIterativeClosestPoint, prints T_target_source and writes the aligned source
// for pcl_viewer.
//
//   penalty_icp_pair source.pcd target.pcd -o aligned.pcd [--penalties pen.txt]
//       [--mode plane|gaussian|g2g] [--max-distance 1.0] [--iterations 50]
//       [--voxel 0.2] [--kernel cauchy --kernel-scale 3 --kernel-adaptive]
//       [--guess guess.txt]
//
// Penalty file: one penalty per line, '#' comments:
//   qx qy qz  px py pz  c_xx c_xy c_xz c_yy c_yz c_zz
// (q in the target frame, p in the source frame, covariance upper triangle in m^2).
// Guess file: 16 numbers, a row-major 4x4 T_target_source (a rigid transform: its
// 3x3 block a rotation, its last row 0 0 0 1).
//
// "converged: yes" (exit 0) needs both ICP's convergence criteria and a plausible
// overlap: at least --min-inliers of the finite source points (after --voxel) within
// --max-distance of the target at the final pose. Otherwise it prints why and exits 2
// (the aligned cloud is still written, for a look).
#include <pcl_penalty_icp/app/cli_checks.h>
#include <pcl_penalty_icp/app/malloc_policy.h>
#include <pcl_penalty_icp/app/omp_wait_policy.h>
#include <pcl_penalty_icp/io/atomic_file.h>
#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/penalty_file.h>
#include <pcl_penalty_icp/penalty_icp.h>

#include <pcl/common/point_tests.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>

using Point = pcl::PointXYZ;
using Cloud = pcl::PointCloud<Point>;

namespace {

Cloud::Ptr
loadCloud(const std::string& path)
{
  auto cloud = pcl::make_shared<Cloud>();
  pcl_penalty_icp::io::loadCloudPcd(path, *cloud);
  if (cloud->empty())
    throw std::runtime_error(path + ": the point cloud is empty");
  return cloud;
}

pcl_penalty_icp::Penalties
loadPenalties(const std::string& path)
{
  pcl_penalty_icp::Penalties out;
  for (const auto& r : pcl_penalty_icp::io::readPenaltyFile(path)) {
    try {
      out.emplace_back(r.point_map, r.point_scan, r.covariance);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(r.where + ": " + e.what());
    }
  }
  return out;
}

Eigen::Matrix4f
loadGuess(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot open guess file " + path);
  Eigen::Matrix4d T;
  for (int i = 0; i < 16; ++i)
    if (!(in >> T(i / 4, i % 4)))
      throw std::runtime_error(path + ": expected 16 numbers (row-major 4x4)");
  std::string rest;
  if (in >> rest)
    throw std::runtime_error(path + ": more than 16 numbers (row-major 4x4), '" + rest
                             + "' follows them");
  if (!T.allFinite())
    throw std::runtime_error(path + ": the guess holds non-finite numbers");
  // A scaled or sheared guess would make ICP start from, and report, a transform
  // that is not a pose.
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double orth
      = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-4 || R.determinant() < 0.0) {
    std::ostringstream os;
    os << path << ": the guess's 3x3 block is not a rotation (max |R^T R - I| " << orth
       << ", det " << R.determinant() << "): give a rigid transform, no scale";
    throw std::runtime_error(os.str());
  }
  if (!T.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9))
    throw std::runtime_error(path + ": the guess's last row must be 0 0 0 1");
  return T.cast<float>();
}

std::size_t
finitePoints(const Cloud& cloud)
{
  std::size_t n = 0;
  for (const Point& p : cloud.points)
    n += pcl::isFinite(p);
  return n;
}

/// The fraction of the finite points of `aligned` within `max_distance` of `target`.
double
inlierRatio(const Cloud& aligned, const Cloud::ConstPtr& target, double max_distance)
{
  pcl::KdTreeFLANN<Point> tree;
  tree.setInputCloud(target);
  pcl::Indices nn(1);
  std::vector<float> d2(1);
  std::size_t finite = 0, inliers = 0;
  for (const Point& p : aligned.points) {
    if (!pcl::isFinite(p))
      continue;
    ++finite;
    if (tree.nearestKSearch(p, 1, nn, d2) == 1 && d2[0] <= max_distance * max_distance)
      ++inliers;
  }
  return finite ? double(inliers) / double(finite) : 0.0;
}

} // namespace

int
main(int argc, char** argv)
{
  pcl_penalty_icp::app::passiveOmpWaitByDefault(argv); // before any thread
  pcl_penalty_icp::app::keepFreedMemoryByDefault();
  CLI::App app{"Align two PCD files with PenaltyIterativeClosestPoint"};
  std::string source_path, target_path, output_path = "aligned.pcd", penalty_path,
                                        guess_path, mode = "plane", kernel = "none";
  double max_distance = 1.0, voxel = 0.0, kernel_scale = 3.0, scale = 0.0;
  double min_inliers = 0.3;
  bool kernel_adaptive = false;
  int iterations = 50;
  namespace ppi_app = pcl_penalty_icp::app;
  app.add_option("source", source_path, "source (scan) PCD")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("target", target_path, "target (map) PCD")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("-o,--output", output_path, "aligned source, binary PCD");
  app.add_option("--penalties", penalty_path, "penalty file")->check(CLI::ExistingFile);
  app.add_option("--guess", guess_path, "initial guess file")->check(CLI::ExistingFile);
  app.add_option("--mode", mode, "cost: plane, gaussian, g2g")
      ->check(CLI::IsMember({"plane", "gaussian", "g2g"}));
  app.add_option("--max-distance", max_distance, "max correspondence distance (m)")
      ->check(ppi_app::positiveReal());
  app.add_option("--iterations", iterations, "max iterations")
      ->check(ppi_app::count(1, 100000));
  app.add_option("--voxel", voxel, "voxel-grid leaf for both clouds (m), 0 = off")
      ->check(ppi_app::finiteReal(0.0));
  app.add_option("--kernel", kernel, "robust kernel: none, huber, cauchy, gm, welsch");
  app.add_option("--kernel-scale", kernel_scale, "robust kernel scale (sigmas)")
      ->check(ppi_app::positiveReal());
  app.add_flag("--kernel-adaptive",
               kernel_adaptive,
               "widen the kernel while the residuals' spread exceeds their model");
  app.add_option("--scale", scale, "s of eq. 7 (m^-2), 0 = from the target")
      ->check(ppi_app::finiteReal(0.0));
  app.add_option("--min-inliers",
                 min_inliers,
                 "fraction of source points within --max-distance for 'converged'")
      ->capture_default_str()
      ->check(ppi_app::finiteReal(0.0, 1.0));
  CLI11_PARSE(app, argc, argv);

  try {
    Cloud::Ptr source = loadCloud(source_path), target = loadCloud(target_path);
    for (const auto& [cloud, path] :
         {std::pair{source, source_path}, {target, target_path}})
      if (finitePoints(*cloud) == 0)
        throw std::runtime_error(path + " has no finite points (all NaN or infinite)");
    const Eigen::Matrix4f guess
        = guess_path.empty() ? Eigen::Matrix4f::Identity() : loadGuess(guess_path);
    if (voxel > 0.0) {
      for (Cloud::Ptr* c : {&source, &target}) {
        auto out = pcl::make_shared<Cloud>();
        pcl::VoxelGrid<Point> vg;
        vg.setLeafSize(voxel, voxel, voxel);
        vg.setInputCloud(*c);
        vg.filter(*out);
        *c = out;
      }
    }
    pcl_penalty_icp::PenaltyIterativeClosestPoint<Point, Point> icp;
    icp.setCostMode(mode == "plane" ? pcl_penalty_icp::CostMode::PointToPlane
                    : mode == "gaussian"
                        ? pcl_penalty_icp::CostMode::PointToGaussian
                        : pcl_penalty_icp::CostMode::GaussianToGaussian);
    icp.setRobustKernel({pcl_penalty_icp::parseRobustKernelType(kernel),
                         kernel_scale,
                         kernel_adaptive});
    icp.setScale(scale);
    icp.setMaxCorrespondenceDistance(max_distance);
    icp.setMaximumIterations(iterations);
    icp.setTransformationEpsilon(1e-8);
    if (!penalty_path.empty())
      icp.setPenalties(loadPenalties(penalty_path));
    icp.setInputSource(source);
    icp.setInputTarget(target);
    Cloud aligned;
    icp.align(aligned, guess);

    const double inliers = inlierRatio(aligned, target, max_distance);
    const bool plausible = icp.hasConverged() && inliers >= min_inliers;
    std::cout << "source " << source->size() << " points, target " << target->size()
              << " points, " << icp.getPenalties().size() << " penalties\n"
              << "converged: " << (plausible ? "yes" : "no") << " after "
              << icp.getTrace().size() << " iterations, fitness "
              << icp.getFitnessScore() << ", inliers " << 100.0 * inliers
              << "% within --max-distance\n";
    if (icp.hasConverged() && !plausible)
      std::cout << "the ICP criteria converged but only " << 100.0 * inliers
                << "% of the source points lie within --max-distance " << max_distance
                << " m of the target (--min-inliers " << 100.0 * min_inliers
                << "%): the alignment failed\n";
    std::cout << "T_target_source =\n" << icp.getFinalTransformation() << "\n";
    // Write the full-resolution source, aligned.
    Cloud full;
    pcl::transformPointCloud(
        *loadCloud(source_path), full, icp.getFinalTransformation());
    pcl_penalty_icp::io::writeFileAtomically(output_path, [&](const std::string& tmp) {
      if (pcl::io::savePCDFileBinary(tmp, full) != 0)
        throw std::runtime_error("PCD writer failed");
    });
    std::cout << "wrote " << output_path << " (view: pcl_viewer " << target_path << " "
              << output_path << ")\n";
    return plausible ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "penalty_icp_pair: " << e.what() << "\n";
    return 1;
  }
}
