#include <pcl_penalty_icp/mapper/deskew.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

/// Exp of a rotation vector.
Eigen::Matrix3d
expRotation(const Eigen::Vector3d& phi)
{
  const double angle = phi.norm();
  if (angle < 1e-12)
    return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

/// Log of a rotation, as a rotation vector.
Eigen::Vector3d
logRotation(const Eigen::Matrix3d& R)
{
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d
hat(const Eigen::Vector3d& v)
{
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// V(phi) of D1 (the left Jacobian of SO(3)).
Eigen::Matrix3d
leftJacobian(const Eigen::Vector3d& phi)
{
  const double a = phi.norm();
  const Eigen::Matrix3d P = hat(phi);
  if (a < 1e-6)
    return Eigen::Matrix3d::Identity() + 0.5 * P + P * P / 6.0;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(a)) / (a * a) * P
         + (a - std::sin(a)) / (a * a * a) * P * P;
}

/// Time fields beyond this from the stamp are not offsets within one sweep.
constexpr double kMaxPointTime = 1.0; // s

} // namespace

Eigen::Matrix3d
ImuRotationFit::rotation(double t) const
{
  const double s = std::clamp((t - t_mid) / half_span, -1.0, 1.0);
  const Eigen::Vector3d p = coeffs * Eigen::Vector4d(1.0, s, s * s, s * s * s);
  return R_scan_imu * R0_inv * expRotation(p) * R_scan_imu.transpose(); // D4
}

Eigen::Vector3d
ImuRotationFit::rate(double t) const
{
  const double s = std::clamp((t - t_mid) / half_span, -1.0, 1.0);
  return R_scan_imu * coeffs * Eigen::Vector4d(0.0, 1.0, 2.0 * s, 3.0 * s * s)
         / half_span;
}

Eigen::Isometry3d
sweepPose(const SweepMotion& motion, double t)
{
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d phi = motion.angular_velocity * t;
  T.translation() = leftJacobian(phi) * motion.linear_velocity * t;
  if (!motion.imu_rotation) {
    T.linear() = expRotation(phi); // D1
    return T;
  }
  const ImuRotationFit& f = *motion.imu_rotation;
  const double lo = f.t_mid - f.half_span, hi = f.t_mid + f.half_span;
  const double tc = std::clamp(t, lo, hi);
  T.linear() = f.rotation(tc) * expRotation(motion.angular_velocity * (t - tc));
  return T;
}

std::optional<ImuRotationFit>
imuRotationFit(const std::vector<io::ImuSample>& samples,
               double stamp,
               double t0,
               double t1,
               const Eigen::Matrix3d& R_scan_imu)
{
  std::vector<const io::ImuSample*> in;
  for (const auto& s : samples)
    if (s.stamp >= stamp + t0 && s.stamp <= stamp + t1
        && s.orientation.coeffs().allFinite() && s.orientation.norm() > 0.5)
      in.push_back(&s);
  if (in.size() < 8 || !(in.back()->stamp - in.front()->stamp >= 0.5 * (t1 - t0)))
    return std::nullopt;
  ImuRotationFit f;
  f.R_scan_imu = R_scan_imu;
  f.t_mid = 0.5 * (in.front()->stamp + in.back()->stamp) - stamp;
  f.half_span = 0.5 * (in.back()->stamp - in.front()->stamp);
  const Eigen::Quaterniond R_ref_inv
      = in[in.size() / 2]->orientation.normalized().conjugate();
  const Eigen::Index n = static_cast<Eigen::Index>(in.size());
  Eigen::MatrixXd A(n, 4), B(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = (in[i]->stamp - stamp - f.t_mid) / f.half_span;
    A.row(i) << 1.0, s, s * s, s * s * s;
    B.row(i)
        = logRotation((R_ref_inv * in[i]->orientation.normalized()).toRotationMatrix())
              .transpose();
  }
  const Eigen::MatrixXd C = A.colPivHouseholderQr().solve(B); // 4 x 3
  if (!C.allFinite())
    return std::nullopt;
  f.coeffs = C.transpose();
  // Exp(p(0))^T: the rotation at the stamp, which D4 takes as the reference.
  const double s0 = std::clamp(-f.t_mid / f.half_span, -1.0, 1.0);
  f.R0_inv = expRotation(f.coeffs * Eigen::Vector4d(1.0, s0, s0 * s0, s0 * s0 * s0))
                 .transpose();
  return f;
}

SweepMotion
constantVelocityMotion(const Eigen::Isometry3d& delta, double dt)
{
  SweepMotion m;
  if (!(std::isfinite(dt) && dt > 0.0) || !delta.matrix().allFinite())
    return m;
  const Eigen::Vector3d phi = logRotation(delta.linear());
  m.angular_velocity = phi / dt;
  m.linear_velocity = leftJacobian(phi).inverse() * delta.translation() / dt;
  m.rotation_source = "constant-velocity";
  m.translation_source = "constant-velocity";
  return m;
}

std::optional<Eigen::Vector3d>
imuAngularVelocity(const std::vector<io::ImuSample>& samples,
                   double t0,
                   double t1,
                   const Eigen::Matrix3d& R_scan_imu)
{
  std::vector<const io::ImuSample*> in;
  for (const auto& s : samples)
    if (s.stamp >= t0 && s.stamp <= t1 && s.orientation.coeffs().allFinite()
        && s.orientation.norm() > 0.5)
      in.push_back(&s);
  if (in.size() < 3 || !(in.back()->stamp - in.front()->stamp >= 0.5 * (t1 - t0)))
    return std::nullopt;
  const double mid = 0.5 * (t0 + t1);
  const io::ImuSample* ref = *std::min_element(
      in.begin(), in.end(), [mid](const io::ImuSample* a, const io::ImuSample* b) {
        return std::abs(a->stamp - mid) < std::abs(b->stamp - mid);
      });
  const Eigen::Quaterniond R_ref_inv = ref->orientation.normalized().conjugate();
  // Least-squares line phi_i = a + w (t_i - t_mean) through the rotation vectors.
  double t_mean = 0.0;
  Eigen::Vector3d phi_mean = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> phi(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    phi[i]
        = logRotation((R_ref_inv * in[i]->orientation.normalized()).toRotationMatrix());
    t_mean += in[i]->stamp;
    phi_mean += phi[i];
  }
  t_mean /= static_cast<double>(in.size());
  phi_mean /= static_cast<double>(in.size());
  double stt = 0.0;
  Eigen::Vector3d stp = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < in.size(); ++i) {
    const double dt = in[i]->stamp - t_mean;
    stt += dt * dt;
    stp += dt * (phi[i] - phi_mean);
  }
  if (!(stt > 0.0))
    return std::nullopt;
  // Rotation vectors in the IMU frame at the reference: the body rate, turned into
  // the scan frame.
  const Eigen::Vector3d w = R_scan_imu * (stp / stt);
  if (!w.allFinite())
    return std::nullopt;
  return w;
}

std::vector<float>
azimuthPointTimes(const pcl::PointCloud<pcl::PointXYZI>& scan,
                  const io::SweepTiming& timing,
                  const Parallelism& parallelism)
{
  std::vector<float> out;
  if (timing.stamp == io::SweepTiming::Stamp::None)
    return out;
  const double r = timing.stamp == io::SweepTiming::Stamp::Start    ? 0.0
                   : timing.stamp == io::SweepTiming::Stamp::Middle ? 0.5
                                                                    : 1.0;
  const double s = timing.clockwise ? -1.0 : 1.0;
  const double two_pi = 2.0 * M_PI;
  out.resize(scan.size(), 0.0f);
  const auto n = static_cast<std::ptrdiff_t>(scan.size());
  // Arithmetic only in the loop: nothing can throw out of the parallel region.
#pragma omp parallel for schedule(                                                     \
    static) if (scan.size() >= parallelism.min_points_for_threads_search)              \
    num_threads(parallelism.ompThreads())
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const auto& p = scan[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      continue;
    double a = s * (std::atan2(double(p.y), double(p.x)) - timing.start_azimuth);
    a = std::fmod(a, two_pi);
    if (a < 0.0)
      a += two_pi;
    out[i] = static_cast<float>((a / two_pi - r) * timing.period); // D3
  }
  return out;
}

std::vector<float>
framePointTimes(const io::Frame& frame,
                std::string& source,
                const Parallelism& parallelism)
{
  source.clear();
  if (!frame.scan)
    return {};
  if (!frame.point_time.empty() && frame.point_time.size() == frame.scan->size()) {
    const auto [lo, hi]
        = std::minmax_element(frame.point_time.begin(), frame.point_time.end());
    if (std::isfinite(*lo) && std::isfinite(*hi) && *lo >= -kMaxPointTime
        && *hi <= kMaxPointTime) {
      source = "point-time";
      return frame.point_time;
    }
    source = "none (point times beyond 1 s of the stamp)";
    return {};
  }
  std::vector<float> t = azimuthPointTimes(*frame.scan, frame.sweep, parallelism);
  if (!t.empty())
    source = "azimuth";
  return t;
}

void
deskewScan(pcl::PointCloud<pcl::PointXYZI>& scan,
           const std::vector<float>& times,
           const SweepMotion& motion,
           const Parallelism& parallelism)
{
  if (times.size() != scan.size())
    throw std::invalid_argument("deskewScan: " + std::to_string(times.size())
                                + " point times for " + std::to_string(scan.size())
                                + " points");
  const auto n = static_cast<std::ptrdiff_t>(scan.size());
  if (n == 0)
    return;
  // D1 at the edges of short time bins, linearly interpolated in between: a dense
  // sweep has a time per point (HDL-64E: 120k), and the exponential of each cost more
  // than the rest of the deskew. The interpolation's error is about h^2 w^2 |p| / 8
  // (h the bin, w the angular rate): 5e-9 m at 100 m for bins of 20 us turning at
  // 1 rad/s, far below the float coordinates' resolution there (8e-6 m). Bins of at
  // most kBin, at most one per 8 points.
  constexpr double kBin = 2e-5;
  double t_lo = std::numeric_limits<double>::infinity(), t_hi = -t_lo;
  for (const float t : times)
    if (std::isfinite(t)) {
      t_lo = std::min(t_lo, static_cast<double>(t));
      t_hi = std::max(t_hi, static_cast<double>(t));
    }
  // poses[k] = D1 at t_lo + k (t_hi - t_lo) / bins; one pose when every finite time is
  // the same (bins = 0), none when no time is finite.
  std::vector<Eigen::Matrix<double, 3, 4>> poses;
  double inv_h = 0.0;
  std::ptrdiff_t bins = 0;
  if (t_hi > t_lo) {
    bins = static_cast<std::ptrdiff_t>(std::ceil((t_hi - t_lo) / kBin));
    bins = std::clamp<std::ptrdiff_t>(bins, 1, std::max<std::ptrdiff_t>(1, n / 8));
    inv_h = static_cast<double>(bins) / (t_hi - t_lo);
  }
  if (t_hi >= t_lo) {
    poses.resize(bins + 1);
    for (std::ptrdiff_t k = 0; k <= bins; ++k) {
      const double t = bins == 0 ? t_lo : t_lo + (t_hi - t_lo) * k / bins;
      poses[k] = sweepPose(motion, t).matrix().topRows<3>();
    }
  }
  // Arithmetic only in the loop: nothing can throw out of the parallel region.
#pragma omp parallel for schedule(                                                     \
    static) if (scan.size() >= parallelism.min_points_for_threads_search)              \
    num_threads(parallelism.ompThreads())
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    auto& p = scan[i];
    const Eigen::Vector4d h(p.x, p.y, p.z, 1.0);
    Eigen::Vector3d q;
    if (!std::isfinite(times[i])) {
      q.setConstant(std::numeric_limits<double>::quiet_NaN()); // no pose at no time
    } else if (bins == 0) {
      q = poses[0] * h; // D2
    } else {
      const double u = (static_cast<double>(times[i]) - t_lo) * inv_h;
      const std::ptrdiff_t k = std::clamp<std::ptrdiff_t>(
          static_cast<std::ptrdiff_t>(std::floor(u)), 0, bins - 1);
      const double a = u - static_cast<double>(k);
      q = (1.0 - a) * (poses[k] * h) + a * (poses[k + 1] * h); // D2
    }
    p.x = static_cast<float>(q.x());
    p.y = static_cast<float>(q.y());
    p.z = static_cast<float>(q.z());
  }
}

} // namespace mapper
} // namespace pcl_penalty_icp
