/**
 * \file streams_from_trajectory.cpp
 * \brief Writes a native dataset from real scans and their ground truth, with GNSS and
 *        IMU streams generated from that ground truth (sim/streams_dataset.h).
 *
 * \code
 * streams_from_trajectory --scans ../shared/data/nuscenes_keyframes --period 0.5 \
 *     --grade float --no-height --seed 1 --out /tmp/nusc_float
 * streams_from_trajectory --scans seq/velodyne --trajectory poses.txt \
 *     --calib calib_velo_to_cam.txt --grade custom --sigma-h 0.1 --sigma-v 0.2 \
 *     --tau 20 --imu ahrs --heading-offset 12 --out /tmp/seq_custom
 * \endcode
 */
#include <pcl_penalty_icp/app/cli_checks.h>
#include <pcl_penalty_icp/sim/streams_dataset.h>

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

int
main(int argc, char** argv)
{
  namespace sim = pcl_penalty_icp::sim;
  namespace ppi_app = pcl_penalty_icp::app;
  CLI::App app{"GNSS/IMU streams from a ground-truth trajectory, with the real scans, "
               "as a pcl_penalty_icp dataset"};
  sim::RealSequenceOptions in;
  std::string out, name, grade = "rtk", status, imu = "ins";
  double sigma_h = 0, sigma_v = 0, tau = 0, heading_offset = 17.0;
  double gnss_rate = 5.0, imu_rate = 100.0, outliers = 0.0, dropouts = 0.0;
  double imu_yaw = NAN;
  std::string sweep = "auto";
  bool sweep_clockwise = false;
  double sweep_period = 0.1, sweep_start_deg = 180.0;
  std::vector<double> lever{0.0, 0.0, 0.0};
  std::uint64_t seed = 1;
  bool quiet = false;
  app.add_option("--scans",
                 in.scans,
                 "folder of .bin/.pcd scans, or a keyframes folder (clouds/, poses/)")
      ->required();
  app.add_option("--trajectory",
                 in.trajectory,
                 "ground truth: TUM file, KITTI pose file or poses folder "
                 "(default: <scans>/poses)");
  app.add_option("--calib",
                 in.calibration,
                 "T_body_scan (p_body = T p_scan): KITTI R:/T: file or 12 numbers");
  app.add_flag("--calib-inverse",
               in.invert_calibration,
               "--calib holds T_scan_body (e.g. a cam_to_velo file)");
  app.add_option("--period", in.period, "s between scans without timestamps.txt")
      ->check(ppi_app::positiveReal(3600.0));
  app.add_option("--grade", grade, "rtk, float, single or custom")
      ->capture_default_str();
  app.add_option("--sigma-h", sigma_h, "horizontal sigma per axis, m (overrides)")
      ->check(ppi_app::finiteReal(0.0, 1000.0));
  app.add_option("--sigma-v", sigma_v, "vertical sigma, m (overrides)")
      ->check(ppi_app::finiteReal(0.0, 1000.0));
  app.add_option("--tau", tau, "error correlation time, s (overrides)")
      ->check(ppi_app::positiveReal(1e6));
  app.add_option("--status", status, "fixed, float or single (custom default: single)");
  app.add_option("--gnss-rate", gnss_rate, "Hz")
      ->capture_default_str()
      ->check(ppi_app::positiveReal(100.0));
  app.add_option("--outliers", outliers, "multipath outlier probability per epoch")
      ->check(ppi_app::finiteReal(0.0, 1.0));
  app.add_option("--dropouts", dropouts, "dropout episodes per second")
      ->check(ppi_app::finiteReal(0.0, 10.0));
  app.add_option("--imu", imu, "ins (true heading) or ahrs (magnetic)")
      ->capture_default_str();
  app.add_option("--heading-offset", heading_offset, "AHRS heading offset, deg")
      ->capture_default_str()
      ->check(ppi_app::finiteReal(-180.0, 180.0));
  app.add_option("--imu-rate", imu_rate, "Hz (0: one sample per scan)")
      ->capture_default_str()
      ->check(ppi_app::finiteReal(0.0, 1000.0));
  app.add_option("--imu-yaw",
                 imu_yaw,
                 "yaw of the IMU (x = forward) in the scan frame, deg (default 90 for "
                 "the keyframes layout, whose lidar y is forward, else 0)")
      ->check(ppi_app::finiteReal(-180.0, 180.0));
  app.add_option("--lever-arm", lever, "antenna in the scan frame, m (x y z)")
      ->expected(3);
  app.add_option("--seed", seed, "random seed (same seed, same bytes)")
      ->capture_default_str();
  app.add_option("--out", out, "output dataset folder")->required();
  app.add_option("--name", name, "dataset name (default streams_<grade>)");
  app.add_option("--sweep",
                 sweep,
                 "where the stamp lies in a sweep, for deskewing scans without a time "
                 "field: auto (KITTI's for .bin scans, none for .pcd), none, start, "
                 "middle or end");
  app.add_flag("--sweep-clockwise", sweep_clockwise, "the lidar spins clockwise");
  app.add_option("--sweep-period", sweep_period, "s per revolution")
      ->check(CLI::PositiveNumber);
  app.add_option("--sweep-start-azimuth", sweep_start_deg, "deg, where a sweep starts")
      ->check(CLI::Range(-360.0, 360.0));
  bool no_height = false;
  app.add_flag("--no-height",
               no_height,
               "the ground truth has no height (a 2D + yaw localization, e.g. "
               "nuScenes): the fixes report none along the normal of its plane");
  app.add_flag("-q,--quiet", quiet, "no progress output");
  CLI11_PARSE(app, argc, argv);

  try {
    sim::StreamsConfig config;
    config.seed = seed;
    config.ground_truth_height = !no_height;
    sim::GnssGrade g;
    if (grade == "custom") {
      if (!app.count("--sigma-h") || !app.count("--sigma-v") || !app.count("--tau"))
        throw std::invalid_argument(
            "--grade custom needs --sigma-h, --sigma-v and --tau");
      g.status = pcl_penalty_icp::io::GnssStatus::Single;
    } else {
      g = sim::receiverGrade(grade);
    }
    if (app.count("--sigma-h"))
      g.sigma_h_m = sigma_h;
    if (app.count("--sigma-v"))
      g.sigma_v_m = sigma_v;
    if (app.count("--tau"))
      g.tau_s = tau;
    if (!status.empty()) {
      using S = pcl_penalty_icp::io::GnssStatus;
      if (status == "fixed")
        g.status = S::Fixed;
      else if (status == "float")
        g.status = S::Float;
      else if (status == "single")
        g.status = S::Single;
      else
        throw std::invalid_argument("unknown --status '" + status
                                    + "' (fixed, float or single)");
    }
    config.gnss.grade = g;
    config.gnss.rate_hz = gnss_rate;
    config.gnss.outlier_probability = outliers;
    config.gnss.dropout_rate_hz = dropouts;
    if (imu == "ins") {
      config.imu = sim::ImuConfig::ins();
    } else if (imu == "ahrs") {
      config.imu = sim::ImuConfig{};
      config.imu.yaw_offset_deg = heading_offset;
    } else {
      throw std::invalid_argument("unknown --imu '" + imu + "' (ins or ahrs)");
    }
    config.imu.rate_hz = imu_rate;
    sim::RealSequence seq = sim::openRealSequence(in);
    if (sweep != "auto") {
      seq.sweep.stamp = pcl_penalty_icp::io::parseSweepStamp(sweep);
      seq.sweep.clockwise = sweep_clockwise;
      seq.sweep.period = sweep_period;
      seq.sweep.start_azimuth = sweep_start_deg * M_PI / 180.0;
    }
    if (std::isnan(imu_yaw))
      imu_yaw = seq.keyframes_layout ? 90.0 : 0.0;
    config.extrinsics.T_scan_imu.linear()
        = Eigen::AngleAxisd(imu_yaw * M_PI / 180.0, Eigen::Vector3d::UnitZ())
              .toRotationMatrix();
    config.extrinsics.gnss_lever_arm_scan << lever[0], lever[1], lever[2];
    if (name.empty())
      name = "streams_" + grade;
    const auto progress = [quiet](std::size_t done, std::size_t total) {
      if (!quiet)
        std::fprintf(stderr,
                     "\r[streams_from_trajectory] scan %zu / %zu%s",
                     done,
                     total,
                     done == total ? "\n" : "");
    };
    const auto s = sim::writeStreamsDataset(seq, config, out, name, progress);
    std::cout << "dataset        " << out << "\n"
              << "ground truth   " << seq.trajectory_kind << ", stamps from "
              << seq.stamp_source << "\n"
              << "scans          " << s.scans << " (" << s.points << " points, "
              << s.duration_s << " s)\n"
              << "gnss / imu     " << s.gnss << " / " << s.imu << " records ("
              << s.gnss_outliers << " outliers)\n"
              << "imu yaw        " << imu_yaw << " deg in the scan frame\n";
  } catch (const std::exception& e) {
    std::cerr << "[streams_from_trajectory] error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
