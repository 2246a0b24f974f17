#include "stacked_scans.h"

#include <pcl_penalty_icp/eval/map_metrics.h>

#include <pcl/common/transforms.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace bench_real {

namespace io = pcl_penalty_icp::io;

StackedScans::StackedScans(const io::Dataset& dataset,
                           int stride,
                           double min_range,
                           double max_range,
                           std::size_t max_scans)
{
  const std::size_t step = static_cast<std::size_t>(std::max(1, stride));
  const std::size_t n
      = max_scans > 0 ? std::min(max_scans, dataset.size()) : dataset.size();
  for (std::size_t i = 0; i < n; ++i) {
    const io::Frame f = dataset.frame(i);
    pcl::PointCloud<pcl::PointXYZ> kept;
    for (std::size_t k = 0; k < f.scan->size(); k += step) {
      const auto& p = (*f.scan)[k];
      const double r = p.getVector3fMap().norm();
      if (std::isfinite(r) && r >= min_range && r <= max_range)
        kept.push_back(pcl::PointXYZ(p.x, p.y, p.z));
    }
    stamps_.push_back(f.stamp);
    scans_.push_back(std::move(kept));
  }
}

StackedScans::Crispness
StackedScans::judge(const std::vector<io::StampedPose>& poses,
                    std::size_t samples) const
{
  pcl::PointCloud<pcl::PointXYZ> stack, moved;
  for (std::size_t i = 0; i < scans_.size(); ++i) {
    const auto it = std::find_if(poses.begin(), poses.end(), [&](const auto& p) {
      return std::abs(p.stamp - stamps_[i]) < 1e-3;
    });
    if (it == poses.end())
      throw std::runtime_error("no pose for the scan at " + std::to_string(stamps_[i])
                               + " s: the crispness would not use the same points");
    pcl::transformPointCloud(scans_[i], moved, it->pose.matrix().cast<float>());
    stack += moved;
  }
  Crispness c;
  c.points = stack.size();
  c.plane_sigma_m = pcl_penalty_icp::eval::meanPlaneThickness(stack, 0.3, samples);
  c.entropy = pcl_penalty_icp::eval::meanMapEntropy(stack, 0.3, samples);
  return c;
}

std::pair<double, double>
scanTimes(const std::string& scans_csv)
{
  std::ifstream f(scans_csv);
  if (!f)
    throw std::runtime_error(scans_csv + ": cannot read");
  std::string line;
  std::getline(f, line);
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');)
    head.push_back(h);
  const auto col = std::find(head.begin(), head.end(), "time_total_ms") - head.begin();
  if (col == static_cast<long>(head.size()))
    throw std::runtime_error(scans_csv + ": no time_total_ms column");
  std::vector<double> t;
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::string v;
    for (long k = 0; k <= col && std::getline(ls, v, ','); ++k)
      ;
    t.push_back(std::atof(v.c_str()));
  }
  if (t.empty())
    return {0.0, 0.0};
  std::sort(t.begin(), t.end());
  const auto pick = [&](double q) {
    return t[std::min(t.size() - 1,
                      static_cast<std::size_t>(std::ceil(q * t.size())) - 1)];
  };
  return {t[t.size() / 2], pick(0.99)};
}

} // namespace bench_real
