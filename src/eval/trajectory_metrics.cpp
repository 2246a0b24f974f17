#include <pcl_penalty_icp/eval/trajectory_metrics.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace eval {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double
rotationAngleDeg(const Eigen::Matrix3d& R)
{
  // Robust angle of a rotation matrix (clamped acos of the trace).
  const double c = std::clamp((R.trace() - 1.0) * 0.5, -1.0, 1.0);
  return std::acos(c) * kRadToDeg;
}

/// Matched pose pairs (estimate, ground truth) by stamp.
struct Matched
{
  std::vector<Eigen::Isometry3d> est;
  std::vector<Eigen::Isometry3d> gt;
};

Matched
match(const std::vector<io::StampedPose>& estimate,
      const std::vector<io::StampedPose>& ground_truth,
      double max_dt)
{
  Matched m;
  for (const auto& [ie, ig] : associateByStamp(estimate, ground_truth, max_dt)) {
    m.est.push_back(estimate[ie].pose);
    m.gt.push_back(ground_truth[ig].pose);
  }
  return m;
}

std::vector<double>
cumulativeDistance(const std::vector<Eigen::Isometry3d>& poses)
{
  std::vector<double> d(poses.size(), 0.0);
  for (std::size_t i = 1; i < poses.size(); ++i)
    d[i] = d[i - 1] + (poses[i].translation() - poses[i - 1].translation()).norm();
  return d;
}

/// Rotation vector of the error R_est R_gt^T in the ground truth's heading frame.
Eigen::Vector3d
headingFrameError(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt)
{
  const Eigen::Matrix3d Rg = gt.linear();
  const double yaw = std::atan2(Rg(1, 0), Rg(0, 0));
  const Eigen::Matrix3d H = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Matrix3d R_err_world = est.linear() * Rg.transpose();
  const Eigen::AngleAxisd aa(H.transpose() * R_err_world * H);
  return aa.axis() * aa.angle();
}

std::vector<std::pair<double, double>>
errorSeries(const std::vector<io::StampedPose>& estimate,
            const std::vector<io::StampedPose>& ground_truth,
            double max_dt,
            int axis,
            double sign)
{
  const Matched m = match(estimate, ground_truth, max_dt);
  const std::vector<double> d = cumulativeDistance(m.gt);
  std::vector<std::pair<double, double>> out;
  out.reserve(m.gt.size());
  for (std::size_t i = 0; i < m.gt.size(); ++i)
    out.emplace_back(d[i],
                     sign * headingFrameError(m.est[i], m.gt[i])[axis] * kRadToDeg);
  return out;
}

} // namespace

std::vector<std::pair<std::size_t, std::size_t>>
associateByStamp(const std::vector<io::StampedPose>& estimate,
                 const std::vector<io::StampedPose>& ground_truth,
                 double max_dt)
{
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (ground_truth.empty())
    return pairs;
  pairs.reserve(estimate.size());
  const auto less = [](const io::StampedPose& p, double s) { return p.stamp < s; };
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const double s = estimate[i].stamp;
    auto it = std::lower_bound(ground_truth.begin(), ground_truth.end(), s, less);
    std::size_t best = ground_truth.size();
    double best_dt = max_dt;
    for (auto c : {it, it == ground_truth.begin() ? it : std::prev(it)}) {
      if (c == ground_truth.end())
        continue;
      const double dt = std::abs(c->stamp - s);
      if (dt <= best_dt) {
        best_dt = dt;
        best = static_cast<std::size_t>(c - ground_truth.begin());
      }
    }
    if (best < ground_truth.size())
      pairs.emplace_back(i, best);
  }
  return pairs;
}

AteResult
absoluteTrajectoryError(const std::vector<io::StampedPose>& estimate,
                        const std::vector<io::StampedPose>& ground_truth,
                        bool align_se3,
                        double max_dt)
{
  AteResult r;
  const Matched m = match(estimate, ground_truth, max_dt);
  r.matched = m.est.size();
  if (m.est.empty())
    return r;

  if (align_se3 && m.est.size() >= 3) {
    Eigen::Matrix3Xd src(3, m.est.size()), dst(3, m.gt.size());
    for (std::size_t i = 0; i < m.est.size(); ++i) {
      src.col(i) = m.est[i].translation();
      dst.col(i) = m.gt[i].translation();
    }
    // Umeyama needs a non-degenerate (non-collinear) point set for the rotation.
    const Eigen::Matrix3Xd centred = src.colwise() - src.rowwise().mean();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(centred * centred.transpose());
    if (es.eigenvalues()(1) > 1e-9 * std::max(1.0, es.eigenvalues()(2)))
      r.alignment.matrix() = Eigen::umeyama(src, dst, false);
  }

  double sum_p = 0.0, sum_r = 0.0;
  for (std::size_t i = 0; i < m.est.size(); ++i) {
    const Eigen::Isometry3d e = r.alignment * m.est[i];
    const double dp = (e.translation() - m.gt[i].translation()).norm();
    const double dr = rotationAngleDeg(m.gt[i].linear().transpose() * e.linear());
    sum_p += dp * dp;
    sum_r += dr * dr;
    r.max_position = std::max(r.max_position, dp);
    r.max_rotation_deg = std::max(r.max_rotation_deg, dr);
  }
  const double n = static_cast<double>(m.est.size());
  r.rmse_position = std::sqrt(sum_p / n);
  r.rmse_rotation_deg = std::sqrt(sum_r / n);
  return r;
}

RpeResult
relativePoseError(const std::vector<io::StampedPose>& estimate,
                  const std::vector<io::StampedPose>& ground_truth,
                  double segment_length_m,
                  double max_dt)
{
  RpeResult r;
  r.segment_length_m = segment_length_m;
  if (!(segment_length_m > 0.0))
    return r;
  const Matched m = match(estimate, ground_truth, max_dt);
  const std::vector<double> d = cumulativeDistance(m.gt);
  double sum_t2 = 0.0, sum_t = 0.0, sum_r2 = 0.0, sum_r = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < m.gt.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < m.gt.size() && d[j] - d[i] < segment_length_m)
      ++j;
    if (j >= m.gt.size())
      break;
    const Eigen::Isometry3d rel_gt = m.gt[i].inverse() * m.gt[j];
    const Eigen::Isometry3d rel_est = m.est[i].inverse() * m.est[j];
    const Eigen::Isometry3d E = rel_gt.inverse() * rel_est;
    const double et = E.translation().norm();
    const double er = rotationAngleDeg(E.linear());
    sum_t2 += et * et;
    sum_t += et;
    sum_r2 += er * er;
    sum_r += er;
    r.max_translation = std::max(r.max_translation, et);
    r.max_rotation_deg = std::max(r.max_rotation_deg, er);
    ++r.segments;
  }
  if (r.segments == 0)
    return r;
  const double n = static_cast<double>(r.segments);
  r.rmse_translation = std::sqrt(sum_t2 / n);
  r.mean_translation = sum_t / n;
  r.mean_translation_percent = 100.0 * r.mean_translation / segment_length_m;
  r.rmse_rotation_deg = std::sqrt(sum_r2 / n);
  r.mean_rotation_deg = sum_r / n;
  return r;
}

Eigen::Vector3d
loopClosureGapVector(const std::vector<io::StampedPose>& estimate,
                     const std::vector<io::StampedPose>& ground_truth,
                     double max_dt)
{
  const auto pairs = associateByStamp(estimate, ground_truth, max_dt);
  if (pairs.size() < 2)
    return Eigen::Vector3d::Zero();
  const auto& a = pairs.front();
  const auto& b = pairs.back();
  const Eigen::Vector3d d_est
      = estimate[b.first].pose.translation() - estimate[a.first].pose.translation();
  const Eigen::Vector3d d_gt = ground_truth[b.second].pose.translation()
                               - ground_truth[a.second].pose.translation();
  return d_est - d_gt;
}

double
loopClosureGap(const std::vector<io::StampedPose>& estimate,
               const std::vector<io::StampedPose>& ground_truth,
               double max_dt)
{
  return loopClosureGapVector(estimate, ground_truth, max_dt).norm();
}

std::vector<std::pair<double, double>>
pitchErrorSeries(const std::vector<io::StampedPose>& estimate,
                 const std::vector<io::StampedPose>& ground_truth,
                 double max_dt)
{
  // Rotation about +y (left) by a positive angle lowers the nose: negate for nose up.
  return errorSeries(estimate, ground_truth, max_dt, 1, -1.0);
}

std::vector<std::pair<double, double>>
rollErrorSeries(const std::vector<io::StampedPose>& estimate,
                const std::vector<io::StampedPose>& ground_truth,
                double max_dt)
{
  // Rotation about +x (forward) by a positive angle lowers the right side.
  return errorSeries(estimate, ground_truth, max_dt, 0, 1.0);
}

double
seriesRms(const std::vector<std::pair<double, double>>& series,
          double from_m,
          double to_m)
{
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& [d, e] : series) {
    if (d < from_m || d > to_m)
      continue;
    sum += e * e;
    ++n;
  }
  return n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n));
}

AteSplit
absoluteTrajectoryErrorSplit(const std::vector<io::StampedPose>& estimate,
                             const std::vector<io::StampedPose>& ground_truth,
                             const Eigen::Vector3d& axis,
                             double max_dt)
{
  if (!axis.allFinite() || !(axis.norm() > 0.0))
    throw std::invalid_argument(
        "absoluteTrajectoryErrorSplit: the axis must be a finite non-zero vector");
  const Eigen::Vector3d a = axis.normalized();
  AteSplit r;
  const Matched m = match(estimate, ground_truth, max_dt);
  r.matched = m.est.size();
  if (m.est.empty())
    return r;
  double along = 0.0, across = 0.0;
  for (std::size_t i = 0; i < m.est.size(); ++i) {
    const Eigen::Vector3d e = m.est[i].translation() - m.gt[i].translation();
    const double v = e.dot(a);
    along += v * v;
    across += (e - v * a).squaredNorm();
  }
  r.rmse_along = std::sqrt(along / static_cast<double>(m.est.size()));
  r.rmse_across = std::sqrt(across / static_cast<double>(m.est.size()));
  return r;
}

std::vector<double>
stepElevationDeg(const std::vector<io::StampedPose>& trajectory, double min_step_m)
{
  std::vector<double> out;
  for (std::size_t k = 0; k + 1 < trajectory.size(); ++k) {
    const Eigen::Isometry3d& T = trajectory[k].pose;
    const Eigen::Vector3d step
        = T.linear().transpose()
          * (trajectory[k + 1].pose.translation() - T.translation());
    const double length = step.norm();
    if (!std::isfinite(length) || length < min_step_m)
      continue;
    out.push_back(std::asin(std::clamp(step.z() / length, -1.0, 1.0)) * kRadToDeg);
  }
  return out;
}

std::vector<double>
travelledDistance(const std::vector<io::StampedPose>& trajectory)
{
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(trajectory.size());
  for (const auto& p : trajectory)
    poses.push_back(p.pose);
  return cumulativeDistance(poses);
}

} // namespace eval
} // namespace pcl_penalty_icp
