#include <pcl_penalty_icp/sim/gnss_model.h>
#include <pcl_penalty_icp/sim/random.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pcl_penalty_icp {
namespace sim {

void
GnssConfig::validate() const
{
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("sim::GnssConfig: " + what);
  };
  if (!(rate_hz > 0.0 && rate_hz <= 100.0))
    bad("rate_hz must lie in (0, 100] Hz");
  if (!(fixed_sigma_h_m > 0.0 && fixed_sigma_v_m > 0.0))
    bad("fixed sigmas must be > 0");
  if (!(float_sigma_h_min_m > 0.0 && float_sigma_h_max_m >= float_sigma_h_min_m))
    bad("float sigmas must satisfy 0 < min <= max");
  if (!(single_sigma_h_min_m > 0.0 && single_sigma_h_max_m >= single_sigma_h_min_m))
    bad("single sigmas must satisfy 0 < min <= max");
  if (!(vertical_factor > 0.0))
    bad("vertical_factor must be > 0");
  if (!(occlusion_fixed >= 0.0 && occlusion_float >= occlusion_fixed
        && occlusion_max > occlusion_float && occlusion_max <= 1.0))
    bad("occlusion thresholds must satisfy 0 <= fixed <= float < max <= 1");
  if (!(smoothing_s >= 0.0 && refix_time_s >= 0.0 && correlation_fixed_s > 0.0
        && correlation_degraded_s > 0.0))
    bad("time constants must be >= 0 (correlation times > 0)");
  if (!(outlier_probability >= 0.0 && outlier_probability <= 1.0))
    bad("outlier_probability must lie in [0, 1]");
  if (!(outlier_min_m >= 0.0 && outlier_max_m >= outlier_min_m))
    bad("outlier sizes must satisfy 0 <= min <= max");
  if (!(dropout_rate_hz >= 0.0 && dropout_min_s >= 0.0
        && dropout_max_s >= dropout_min_s))
    bad("dropout rate must be >= 0 and durations 0 <= min <= max");
  if (!(optimistic_factor >= 1.0))
    bad("optimistic_factor must be >= 1");
  if (grade) {
    if (grade->status == io::GnssStatus::NoFix)
      bad("a grade's status must be Fixed, Float or Single");
    if (!(grade->sigma_h_m >= 0.0 && grade->sigma_v_m >= 0.0
          && std::isfinite(grade->sigma_h_m) && std::isfinite(grade->sigma_v_m)))
      bad("a grade's sigmas must be finite and >= 0");
    if (!(grade->tau_s > 0.0 && std::isfinite(grade->tau_s)))
      bad("a grade's tau_s must be finite and > 0");
  }
}

GnssModel::GnssModel(const GnssConfig& config, std::uint64_t seed)
: config_(config)
, seed_(seed)
{
  config_.validate();
}

std::vector<GnssSample>
GnssModel::simulate(
    double t0,
    double t1,
    const std::function<Eigen::Vector3d(double)>& antenna_at,
    const std::function<double(const Eigen::Vector3d&)>& occlusion_at) const
{
  const GnssConfig& c = config_;
  Rng rng(subSeed(seed_, Stream::Gnss));
  const double dt = 1.0 / c.rate_hz;
  const double ellipse_angle = rng.uniform(0.0, M_PI);
  const double aspect = rng.uniform(1.0, 1.5);
  std::vector<GnssSample> out;
  Eigen::Vector3d z = rng.normal3();
  double occ_smooth = -1.0;
  double clear_time = c.refix_time_s; // converged before the run starts
  double dropout_until = -1e300;
  bool dropout_silent = false;
  Eigen::Vector3d last_position = antenna_at(t0);
  const long n = static_cast<long>(std::floor((t1 - t0) * c.rate_hz + 1e-9)) + 1;
  for (long k = 0; k < n; ++k) {
    const double t = t0 + k * dt;
    const Eigen::Vector3d truth = antenna_at(t);
    // A grade receiver sees no sky: its outliers and dropouts come at full rate.
    const double occ_now = c.grade ? 1.0 : std::clamp(occlusion_at(truth), 0.0, 1.0);
    const double alpha
        = c.smoothing_s > 0.0 ? 1.0 - std::exp(-dt / c.smoothing_s) : 1.0;
    occ_smooth
        = occ_smooth < 0.0 ? occ_now : occ_smooth + alpha * (occ_now - occ_smooth);
    const double occ = occ_smooth;
    clear_time = occ < c.occlusion_fixed ? clear_time + dt : 0.0;

    // Status and applied sigmas.
    io::GnssStatus status;
    double sh, sv;
    if (c.grade) {
      status = c.grade->status;
      sh = c.grade->sigma_h_m;
      sv = c.grade->sigma_v_m;
    } else if (occ < c.occlusion_fixed && clear_time >= c.refix_time_s) {
      status = io::GnssStatus::Fixed;
      sh = c.fixed_sigma_h_m;
      sv = c.fixed_sigma_v_m;
    } else if (occ < c.occlusion_float) {
      status = io::GnssStatus::Float;
      const double f
          = std::clamp((occ - c.occlusion_fixed)
                           / std::max(1e-9, c.occlusion_float - c.occlusion_fixed),
                       0.0,
                       1.0);
      sh = c.float_sigma_h_min_m + f * (c.float_sigma_h_max_m - c.float_sigma_h_min_m);
      sv = c.vertical_factor * sh;
    } else {
      status = io::GnssStatus::Single;
      const double f = std::clamp(
          (occ - c.occlusion_float) / (c.occlusion_max - c.occlusion_float), 0.0, 1.0);
      sh = c.single_sigma_h_min_m
           + f * (c.single_sigma_h_max_m - c.single_sigma_h_min_m);
      sv = c.vertical_factor * sh;
    }
    // Horizontal error ellipse (fixed orientation, aspect preserved area).
    const double ca = std::cos(ellipse_angle), sa = std::sin(ellipse_angle);
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    R.topLeftCorner<2, 2>() << ca, -sa, sa, ca;
    const double asp = c.grade ? 1.0 : aspect; // a grade's sigma is per axis
    const Eigen::Vector3d sig(sh * std::sqrt(asp), sh / std::sqrt(asp), sv);
    const Eigen::Matrix3d L = R * sig.asDiagonal();
    Eigen::Matrix3d applied = L * L.transpose();
    applied = (0.5 * (applied + applied.transpose())).eval(); // exactly symmetric

    // Unit Gauss-Markov state, advanced every epoch (also in dropouts).
    const double tau = c.grade                           ? c.grade->tau_s
                       : status == io::GnssStatus::Fixed ? c.correlation_fixed_s
                                                         : c.correlation_degraded_s;
    // A grade receiver has outliers and dropouts whatever its status.
    const bool degraded = c.grade || status != io::GnssStatus::Fixed;
    const double a = std::exp(-dt / tau);
    const double b = std::sqrt(1.0 - a * a);
    z = a * z + b * rng.normal3();
    // Random draws happen unconditionally so the streams stay aligned.
    const double u_outlier = rng.uniform();
    const double outlier_size = rng.uniform(c.outlier_min_m, c.outlier_max_m);
    const double outlier_dir = rng.uniform(0.0, 2.0 * M_PI);
    const double u_drop = rng.uniform();
    const double drop_len = rng.uniform(c.dropout_min_s, c.dropout_max_s);
    const bool drop_silent = rng.bernoulli(0.5);

    if (t >= dropout_until && degraded && u_drop < c.dropout_rate_hz * occ * dt) {
      dropout_until = t + drop_len;
      dropout_silent = drop_silent;
    }
    GnssSample s;
    s.true_position = truth;
    s.occlusion = occ;
    s.fix.stamp = t;
    if (t < dropout_until) {
      if (dropout_silent)
        continue;
      s.fix.status = io::GnssStatus::NoFix;
      s.fix.position_enu = last_position;
      s.fix.covariance = Eigen::Matrix3d::Identity() * 1e4;
      s.applied_covariance = s.fix.covariance;
      out.push_back(s);
      continue;
    }
    Eigen::Vector3d error = L * z;
    if (degraded && u_outlier < c.outlier_probability * occ) {
      s.outlier = true;
      error += outlier_size
               * Eigen::Vector3d(std::cos(outlier_dir), std::sin(outlier_dir), 0.3);
    }
    s.fix.status = status;
    s.fix.position_enu = truth + error;
    s.applied_covariance = applied;
    const double shrink
        = c.optimistic ? 1.0 / (c.optimistic_factor * c.optimistic_factor) : 1.0;
    s.fix.covariance = applied * shrink;
    if (c.grade)
      for (int k = 0; k < 3; ++k)
        s.fix.covariance(k, k)
            = std::max(s.fix.covariance(k, k), kMinReportedSigma * kMinReportedSigma);
    last_position = s.fix.position_enu;
    out.push_back(s);
  }
  return out;
}

std::vector<io::GnssFix>
GnssModel::fixes(const std::vector<GnssSample>& samples)
{
  std::vector<io::GnssFix> out;
  out.reserve(samples.size());
  for (const GnssSample& s : samples)
    out.push_back(s.fix);
  return out;
}

} // namespace sim
} // namespace pcl_penalty_icp
