// penalty_icp_pair: aligns a source PCD to a target PCD with
// PenaltyIterativeClosestPoint, prints T_target_source and writes the aligned source
// for pcl_viewer.
//
//   penalty_icp_pair source.pcd target.pcd -o aligned.pcd [--penalties pen.txt]
//       [--mode plane|gaussian|g2g] [--max-distance 1.0] [--iterations 50]
//       [--voxel 0.2] [--kernel huber --kernel-scale 3] [--guess guess.txt]
//
// Penalty file: one penalty per line, '#' comments:
//   qx qy qz  px py pz  c_xx c_xy c_xz c_yy c_yz c_zz
// (q in the target frame, p in the source frame, covariance upper triangle in m^2).
// Guess file: 16 numbers, a row-major 4x4 T_target_source.
#include <pcl_penalty_icp/io/atomic_file.h>
#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/penalty_file.h>
#include <pcl_penalty_icp/penalty_icp.h>

#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>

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
  Eigen::Matrix4f T;
  for (int i = 0; i < 16; ++i)
    if (!(in >> T(i / 4, i % 4)))
      throw std::runtime_error(path + ": expected 16 numbers (row-major 4x4)");
  return T;
}

} // namespace

int
main(int argc, char** argv)
{
  CLI::App app{"Align two PCD files with PenaltyIterativeClosestPoint"};
  std::string source_path, target_path, output_path = "aligned.pcd", penalty_path,
                                        guess_path, mode = "plane", kernel = "none";
  double max_distance = 1.0, voxel = 0.0, kernel_scale = 3.0, scale = 0.0;
  int iterations = 50;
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
  app.add_option("--max-distance", max_distance, "max correspondence distance (m)");
  app.add_option("--iterations", iterations, "max iterations");
  app.add_option("--voxel", voxel, "voxel-grid leaf for both clouds (m), 0 = off");
  app.add_option("--kernel", kernel, "robust kernel: none, huber, cauchy, gm, welsch");
  app.add_option("--kernel-scale", kernel_scale, "robust kernel scale (sigmas)");
  app.add_option("--scale", scale, "s of eq. 7 (m^-2), 0 = from the target");
  CLI11_PARSE(app, argc, argv);

  try {
    Cloud::Ptr source = loadCloud(source_path), target = loadCloud(target_path);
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
    icp.setRobustKernel({pcl_penalty_icp::parseRobustKernelType(kernel), kernel_scale});
    icp.setScale(scale);
    icp.setMaxCorrespondenceDistance(max_distance);
    icp.setMaximumIterations(iterations);
    icp.setTransformationEpsilon(1e-8);
    if (!penalty_path.empty())
      icp.setPenalties(loadPenalties(penalty_path));
    const Eigen::Matrix4f guess
        = guess_path.empty() ? Eigen::Matrix4f::Identity() : loadGuess(guess_path);
    icp.setInputSource(source);
    icp.setInputTarget(target);
    Cloud aligned;
    icp.align(aligned, guess);

    std::cout << "source " << source->size() << " points, target " << target->size()
              << " points, " << icp.getPenalties().size() << " penalties\n"
              << "converged: " << (icp.hasConverged() ? "yes" : "no") << " after "
              << icp.getTrace().size() << " iterations, fitness "
              << icp.getFitnessScore() << "\nT_target_source =\n"
              << icp.getFinalTransformation() << "\n";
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
    return icp.hasConverged() ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "penalty_icp_pair: " << e.what() << "\n";
    return 1;
  }
}
