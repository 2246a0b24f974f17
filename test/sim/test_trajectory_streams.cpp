// GNSS/IMU streams generated from a ground-truth trajectory: same seed same bytes, a
// zero-error grade gives the truth, each grade's sigma and tau as configured, the
// manifest's heading reference, and clear errors for bad input.
#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/io/native_dataset_writer.h>
#include <pcl_penalty_icp/sim/streams_dataset.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using namespace pcl_penalty_icp;
using namespace pcl_penalty_icp::sim;

namespace {

/// A drive around a 200 m circle at 5 m/s with a gentle slope, one pose per `dt`.
std::vector<io::StampedPose>
circleDrive(double duration, double dt)
{
  std::vector<io::StampedPose> out;
  const double r = 200.0, v = 5.0;
  for (double t = 0.0; t <= duration + 1e-9; t += dt) {
    const double a = v * t / r;
    io::StampedPose p;
    p.stamp = t;
    p.pose.translation() = Eigen::Vector3d(
        r * std::sin(a), r * (1 - std::cos(a)), 2.0 * std::sin(0.01 * t));
    p.pose.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    out.push_back(p);
  }
  return out;
}

/// A keyframes folder (clouds/N.pcd, poses/N.txt) of n small scans along circleDrive.
fs::path
makeKeyframes(const std::string& name, std::size_t n, std::size_t poses)
{
  const fs::path dir = fs::temp_directory_path() / ("ppi_streams_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "clouds");
  fs::create_directories(dir / "poses");
  const auto drive = circleDrive(0.5 * n, 0.5);
  for (std::size_t i = 0; i < n; ++i) {
    pcl::PointCloud<pcl::PointXYZI> scan;
    for (int k = 0; k < 50; ++k) {
      pcl::PointXYZI p;
      p.x = 0.1f * k;
      p.y = static_cast<float>(i);
      p.z = -1.5f;
      p.intensity = static_cast<float>(k);
      scan.push_back(p);
    }
    io::saveScanPcd((dir / "clouds" / (std::to_string(i) + ".pcd")).string(), scan);
  }
  for (std::size_t i = 0; i < poses; ++i) {
    std::ofstream f(dir / "poses" / (std::to_string(i) + ".txt"));
    f.precision(17);
    const Eigen::Matrix4d T = drive[i].pose.matrix();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        f << T(r, c) << (r == 2 && c == 3 ? "\n" : " ");
  }
  return dir;
}

std::map<std::string, std::string>
readAll(const fs::path& dir)
{
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) {
      std::ifstream f(e.path(), std::ios::binary);
      std::ostringstream s;
      s << f.rdbuf();
      out[fs::relative(e.path(), dir).string()] = s.str();
    }
  return out;
}

StreamsConfig
zeroErrorConfig()
{
  StreamsConfig c;
  c.gnss.grade = GnssGrade{io::GnssStatus::Fixed, 0.0, 0.0, 30.0};
  c.imu = ImuConfig::ins();
  c.imu.roll_pitch_sigma_deg = c.imu.yaw_sigma_deg = c.imu.yaw_wander_deg = 0.0;
  c.extrinsics.gnss_lever_arm_scan = Eigen::Vector3d(0.3, -0.1, 0.8);
  return c;
}

} // namespace

TEST(TrajectoryStreams, SameSeedSameBytesOtherSeedOtherStreams)
{
  const fs::path in = makeKeyframes("det", 12, 12);
  RealSequenceOptions o;
  o.scans = in.string();
  o.period = 0.5;
  const RealSequence seq = openRealSequence(o);
  StreamsConfig c;
  c.gnss.grade = receiverGrade("float");
  c.gnss.outlier_probability = 0.05;
  c.gnss.dropout_rate_hz = 0.1;
  c.seed = 5;
  const fs::path a = in / "out_a", b = in / "out_b", d = in / "out_c";
  writeStreamsDataset(seq, c, a.string(), "det");
  writeStreamsDataset(seq, c, b.string(), "det");
  c.seed = 6;
  writeStreamsDataset(seq, c, d.string(), "det");
  const auto fa = readAll(a), fb = readAll(b), fc = readAll(d);
  ASSERT_EQ(fa.size(), fb.size());
  ASSERT_TRUE(fa.count("manifest.yaml") && fa.count("groundtruth.tum"));
  for (const auto& [name, bytes] : fa)
    EXPECT_TRUE(bytes == fb.at(name)) << name << " differs for the same seed";
  EXPECT_NE(fa.at("gnss.csv"), fc.at("gnss.csv"));
  EXPECT_NE(fa.at("imu.csv"), fc.at("imu.csv"));
  EXPECT_EQ(fa.at("groundtruth.tum"), fc.at("groundtruth.tum"));
  fs::remove_all(in);
}

TEST(TrajectoryStreams, ZeroErrorGradeReproducesTheGroundTruth)
{
  const fs::path in = makeKeyframes("zero", 10, 10);
  RealSequenceOptions o;
  o.scans = in.string();
  o.period = 0.5;
  const RealSequence seq = openRealSequence(o);
  const StreamsConfig c = zeroErrorConfig();
  const fs::path out = in / "out";
  writeStreamsDataset(seq, c, out.string(), "zero");
  const auto ds = io::NativeDataset::open(out.string());
  ASSERT_EQ(ds->groundTruth().size(), 10u);
  EXPECT_EQ(ds->info().imu_heading, io::HeadingReference::True);
  EXPECT_TRUE(ds->info().extrinsics.gnss_lever_arm_scan.isApprox(
      c.extrinsics.gnss_lever_arm_scan));
  // The map frame is the first scan's frame.
  EXPECT_TRUE(
      ds->groundTruth().front().pose.isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  ASSERT_EQ(ds->gnss().size(), static_cast<std::size_t>(4.5 * 5) + 1);
  for (const io::GnssFix& f : ds->gnss()) {
    const Eigen::Vector3d truth
        = interpolatePose(seq.trajectory, f.stamp) * c.extrinsics.gnss_lever_arm_scan;
    EXPECT_EQ(f.position_enu, truth) << "at " << f.stamp; // exactly, bit for bit
    EXPECT_EQ(f.status, io::GnssStatus::Fixed);
    EXPECT_DOUBLE_EQ(f.covariance(0, 0), kMinReportedSigma * kMinReportedSigma);
  }
  for (std::size_t i = 0; i < ds->size(); ++i) {
    const io::Frame fr = ds->frame(i);
    ASSERT_TRUE(fr.imu);
    const Eigen::Matrix3d R_map_imu = ds->groundTruth()[i].pose.linear();
    EXPECT_LT(Eigen::AngleAxisd(fr.imu->orientation.toRotationMatrix().transpose()
                                * R_map_imu)
                  .angle(),
              1e-9);
    ASSERT_EQ(fr.scan->size(), 50u);
    EXPECT_FLOAT_EQ((*fr.scan)[0].y, static_cast<float>(i));
  }
  fs::remove_all(in);
}

// The errors of each grade over 200 000 s (a GM error with tau 40 s has ~2500
// independent stretches): sigma and tau estimated from the samples match the
// configured ones within 10%. The estimates' relative standard deviations are about
// sqrt(tau / T) = 1.4% for sigma and sqrt(2 tau / T) = 2% per axis for tau, so a 10%
// miss is a > 5-sigma event; the seed is fixed, so the test fails only if the model
// (the Gauss-Markov recursion, the sigma per axis or the vertical sigma) changes.
TEST(TrajectoryStreams, EachGradeHasItsConfiguredSigmaAndTau)
{
  const double duration = 200000.0, dt = 1.0;
  const auto truth = circleDrive(duration, 10.0);
  for (const std::string name : {"rtk", "float", "single"}) {
    StreamsConfig c;
    c.gnss.grade = receiverGrade(name);
    c.gnss.rate_hz = 1.0 / dt;
    c.imu.rate_hz = 0.0; // no IMU samples: not judged here
    c.seed = 3;
    const auto s = simulateStreams(truth, 0.0, duration, c);
    ASSERT_EQ(s.gnss.size(), static_cast<std::size_t>(duration / dt) + 1) << name;
    std::vector<Eigen::Vector3d> e;
    for (const GnssSample& g : s.gnss) {
      ASSERT_EQ(g.fix.status, c.gnss.grade->status);
      e.push_back(g.fix.position_enu - g.true_position);
    }
    Eigen::Vector3d sum2 = Eigen::Vector3d::Zero(), lag1 = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < e.size(); ++k) {
      sum2 += e[k].cwiseProduct(e[k]);
      if (k + 1 < e.size())
        lag1 += e[k].cwiseProduct(e[k + 1]);
    }
    const double n = static_cast<double>(e.size());
    const double sigma_h = std::sqrt((sum2.x() + sum2.y()) / (2 * n));
    const double sigma_v = std::sqrt(sum2.z() / n);
    const GnssGrade& g = *c.gnss.grade;
    EXPECT_NEAR(sigma_h / g.sigma_h_m, 1.0, 0.1) << name;
    EXPECT_NEAR(sigma_v / g.sigma_v_m, 1.0, 0.1) << name;
    EXPECT_GT(g.sigma_v_m, g.sigma_h_m) << name << ": up must be worse";
    for (int axis = 0; axis < 3; ++axis) {
      const double rho = lag1[axis] / sum2[axis];
      const double tau = -dt / std::log(rho);
      EXPECT_NEAR(tau / g.tau_s, 1.0, 0.1) << name << " axis " << axis;
    }
    // The reported covariance is the applied one.
    const Eigen::Matrix3d cov = s.gnss.front().fix.covariance;
    EXPECT_NEAR(cov(0, 0), g.sigma_h_m * g.sigma_h_m, 1e-12);
    EXPECT_NEAR(cov(2, 2), g.sigma_v_m * g.sigma_v_m, 1e-12);
  }
}

TEST(TrajectoryStreams, InsHasTrueHeadingAhrsItsOffset)
{
  const auto truth = circleDrive(600.0, 1.0);
  for (const bool ins : {true, false}) {
    StreamsConfig c;
    c.imu = ins ? ImuConfig::ins() : ImuConfig{};
    c.imu.rate_hz = 10.0;
    c.extrinsics.T_scan_imu.linear()
        = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const auto s = simulateStreams(truth, 0.0, 600.0, c);
    double sum = 0.0;
    for (const io::ImuSample& m : s.imu) {
      const Eigen::Matrix3d R_map_imu
          = interpolatePose(truth, m.stamp).linear() * c.extrinsics.T_scan_imu.linear();
      const Eigen::Matrix3d dR
          = m.orientation.toRotationMatrix() * R_map_imu.transpose();
      sum += std::atan2(dR(1, 0), dR(0, 0));
    }
    const double mean_deg = sum / s.imu.size() * 180.0 / M_PI;
    EXPECT_NEAR(mean_deg, ins ? 0.0 : 17.0, ins ? 0.1 : 1.5) << (ins ? "INS" : "AHRS");
  }
  ImuConfig bad = ImuConfig::ins();
  bad.yaw_offset_deg = 5.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(TrajectoryStreams, ManifestWithoutHeadingKeyIsMagnetic)
{
  const fs::path dir = fs::temp_directory_path() / "ppi_streams_manifest";
  fs::remove_all(dir);
  {
    io::NativeDatasetWriter w(dir.string());
    w.finish({});
  }
  EXPECT_EQ(io::NativeDataset::open(dir.string())->info().imu_heading,
            io::HeadingReference::Magnetic);
  const std::string manifest = (dir / "manifest.yaml").string();
  std::ofstream(manifest, std::ios::app) << "imu_heading: compass\n";
  try {
    io::NativeDataset::open(dir.string());
    ADD_FAILURE() << "an unknown imu_heading was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(manifest), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("compass"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

namespace {

/// The message of what `f` throws ("" when it does not throw).
template <typename F>
std::string
errorOf(F f)
{
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(TrajectoryStreams, BadInputGivesAClearErrorNamingTheFile)
{
  // A pose count that differs from the scan count.
  const fs::path in = makeKeyframes("bad", 8, 7);
  RealSequenceOptions o;
  o.scans = in.string();
  o.period = 0.5;
  std::string e = errorOf([&] { openRealSequence(o); });
  EXPECT_NE(e.find((in / "poses").string()), std::string::npos) << e;
  EXPECT_NE(e.find("7 poses for 8 scans"), std::string::npos) << e;

  // No stamps and no stated period.
  o.period = 0.0;
  e = errorOf([&] { openRealSequence(o); });
  EXPECT_NE(e.find((in / "clouds").string()), std::string::npos) << e;
  EXPECT_NE(e.find("--period"), std::string::npos) << e;

  // A TUM trajectory ending before the last scan (scans at 0 .. 3.5 s).
  const fs::path tum = in / "short.tum";
  io::writeTum(tum.string(), circleDrive(3.0, 0.5));
  o.period = 0.5;
  o.trajectory = tum.string();
  e = errorOf([&] { openRealSequence(o); });
  EXPECT_NE(e.find(tum.string()), std::string::npos) << e;
  EXPECT_NE(e.find("does not cover"), std::string::npos) << e;
  // ... and one that covers them is accepted.
  io::writeTum(tum.string(), circleDrive(4.0, 0.1));
  EXPECT_EQ(openRealSequence(o).ground_truth.size(), 8u);

  // A trajectory that is neither TUM nor KITTI.
  const fs::path junk = in / "junk.txt";
  std::ofstream(junk) << "1 2 3\n";
  o.trajectory = junk.string();
  e = errorOf([&] { openRealSequence(o); });
  EXPECT_NE(e.find(junk.string()), std::string::npos) << e;

  // An unknown grade.
  e = errorOf([] { receiverGrade("dgps"); });
  EXPECT_NE(e.find("'dgps'"), std::string::npos) << e;
  EXPECT_NE(e.find("rtk, float, single"), std::string::npos) << e;
  fs::remove_all(in);
}

TEST(TrajectoryStreams, ReadsTheSharedNuscenesKeyframes)
{
  const fs::path dir = fs::path(PPI_SHARED_DATA_DIR) / "nuscenes_keyframes";
  if (!fs::is_directory(dir))
    GTEST_SKIP() << dir << " not found (the shared real data is absent)";
  RealSequenceOptions o;
  o.scans = dir.string();
  o.period = 0.5;
  const RealSequence seq = openRealSequence(o);
  ASSERT_EQ(seq.scan_files.size(), 39u);
  EXPECT_TRUE(seq.keyframes_layout);
  EXPECT_EQ(fs::path(seq.scan_files[10]).filename(), "10.pcd"); // numeric order
  EXPECT_DOUBLE_EQ(seq.stamps.back(), 19.0);
  EXPECT_TRUE(
      seq.ground_truth.front().pose.isApprox(Eigen::Isometry3d::Identity(), 1e-9));
  // About 91 m of driving (shared data README).
  double travelled = 0.0;
  for (std::size_t i = 1; i < seq.ground_truth.size(); ++i)
    travelled += (seq.ground_truth[i].pose.translation()
                  - seq.ground_truth[i - 1].pose.translation())
                     .norm();
  EXPECT_NEAR(travelled, 91.0, 10.0);
}

TEST(TrajectoryStreams, KittiBinScansDeclareKittiSweepTimingPcdScansNone)
{
  // The same drive as .bin files (KITTI velodyne records) and as PCD keyframes: the
  // dataset of the .bin scans says KITTI's sweep timing (so the mapper deskews them
  // from the azimuth), the PCD one says none.
  const fs::path kf = makeKeyframes("sweep", 4, 4);
  const fs::path bins = kf / "bins";
  fs::create_directories(bins);
  std::ofstream tum(kf / "gt.tum");
  tum.precision(17);
  for (std::size_t i = 0; i < 4; ++i) {
    std::ofstream b(bins / (std::to_string(i) + ".bin"), std::ios::binary);
    for (int k = 0; k < 20; ++k) {
      const float v[4] = {5.0f + k, 1.0f, -1.5f, 0.5f};
      b.write(reinterpret_cast<const char*>(v), sizeof(v));
    }
    tum << 0.5 * i << " " << 2.0 * i << " 0 0 0 0 0 1\n";
  }
  tum.close();
  RealSequenceOptions o;
  o.scans = bins.string();
  o.trajectory = (kf / "gt.tum").string();
  o.period = 0.5;
  const RealSequence bin_seq = openRealSequence(o);
  EXPECT_EQ(bin_seq.sweep.stamp, io::SweepTiming::Stamp::Middle);
  writeStreamsDataset(bin_seq, zeroErrorConfig(), (kf / "out_bin").string(), "bin");
  const auto bin_ds = io::NativeDataset::open((kf / "out_bin").string());
  EXPECT_EQ(bin_ds->info().sweep.stamp, io::SweepTiming::Stamp::Middle);
  EXPECT_FALSE(bin_ds->info().sweep.clockwise);

  RealSequenceOptions k;
  k.scans = kf.string();
  k.period = 0.5;
  const RealSequence pcd_seq = openRealSequence(k);
  writeStreamsDataset(pcd_seq, zeroErrorConfig(), (kf / "out_pcd").string(), "pcd");
  EXPECT_EQ(io::NativeDataset::open((kf / "out_pcd").string())->info().sweep.stamp,
            io::SweepTiming::Stamp::None);
  fs::remove_all(kf);
}

// A ground truth from a 2D localization (flat, seen from a tilted sensor): without
// height the fixes keep their values and their covariance in the plane, and report
// kNoHeightSigma along the plane's normal.
TEST(TrajectoryStreams, AGroundTruthWithoutHeightGivesFixesWithoutHeight)
{
  const Eigen::Matrix3d tilt
      = Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).matrix();
  auto drive = circleDrive(60.0, 0.5);
  for (auto& p : drive) {
    p.pose.translation().z() = 0.0; // the localization's flat world
    p.pose = Eigen::Isometry3d(tilt) * p.pose;
  }
  const Eigen::Vector3d n = tilt * Eigen::Vector3d::UnitZ();
  StreamsConfig with;
  with.gnss.grade = receiverGrade("rtk");
  StreamsConfig without = with;
  without.ground_truth_height = false;
  const auto a = simulateStreams(drive, 0.0, 60.0, with);
  const auto b = simulateStreams(drive, 0.0, 60.0, without);
  ASSERT_EQ(a.gnss.size(), b.gnss.size());
  ASSERT_FALSE(a.gnss.empty());
  const Eigen::Vector3d u = n.cross(Eigen::Vector3d::UnitY()).normalized();
  const Eigen::Vector3d w = n.cross(u);
  for (std::size_t i = 0; i < a.gnss.size(); ++i) {
    const Eigen::Matrix3d& Ca = a.gnss[i].fix.covariance;
    const Eigen::Matrix3d& Cb = b.gnss[i].fix.covariance;
    EXPECT_EQ(a.gnss[i].fix.position_enu, b.gnss[i].fix.position_enu);
    EXPECT_NEAR(n.dot(Cb * n), n.dot(Ca * n) + kNoHeightSigma * kNoHeightSigma, 1e-6);
    EXPECT_NEAR(u.dot(Cb * u), u.dot(Ca * u), 1e-9);
    EXPECT_NEAR(w.dot(Cb * w), w.dot(Ca * w), 1e-9);
  }
  EXPECT_EQ(a.imu.size(), b.imu.size());
}
