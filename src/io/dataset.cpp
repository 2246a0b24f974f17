#include <pcl_penalty_icp/io/dataset.h>
#include <pcl_penalty_icp/io/frame_sync.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {

std::string
DatasetInfo::summary() const
{
  std::ostringstream s;
  s << "dataset:   " << kind << " at " << path << "\n"
    << "scans:     " << num_scans << "\n"
    << "GNSS:      " << num_gnss << " records\n"
    << "IMU:       " << num_imu << " records\n";
  s.setf(std::ios::fixed);
  s.precision(3);
  s << "time span: " << first_stamp << " .. " << last_stamp << " s ("
    << (last_stamp - first_stamp) << " s)\n";
  return s.str();
}

SweepTiming::Stamp
parseSweepStamp(const std::string& name)
{
  if (name == "none")
    return SweepTiming::Stamp::None;
  if (name == "start")
    return SweepTiming::Stamp::Start;
  if (name == "middle")
    return SweepTiming::Stamp::Middle;
  if (name == "end")
    return SweepTiming::Stamp::End;
  throw std::invalid_argument("unknown sweep stamp reference '" + name
                              + "' (none, start, middle, end)");
}

std::string
toString(SweepTiming::Stamp stamp)
{
  switch (stamp) {
  case SweepTiming::Stamp::Start:
    return "start";
  case SweepTiming::Stamp::Middle:
    return "middle";
  case SweepTiming::Stamp::End:
    return "end";
  case SweepTiming::Stamp::None:
    break;
  }
  return "none";
}

Frame
Dataset::frame(std::size_t i) const
{
  if (i >= size())
    throw std::out_of_range("Dataset::frame: index " + std::to_string(i)
                            + " out of range (" + std::to_string(size()) + " scans in "
                            + info_.path + ")");
  Frame f;
  f.index = i;
  f.stamp = scan_stamps_[i];
  f.scan.reset(new pcl::PointCloud<pcl::PointXYZI>);
  loadScan(i, *f.scan, f.point_time);
  f.gnss = interpolateFix(gnss_, f.stamp);
  f.imu = interpolateImu(imu_, f.stamp);
  const auto first
      = std::lower_bound(imu_.begin(),
                         imu_.end(),
                         f.stamp - Frame::kImuWindow,
                         [](const ImuSample& s, double t) { return s.stamp < t; });
  for (auto it = first; it != imu_.end() && it->stamp <= f.stamp + Frame::kImuWindow;
       ++it)
    f.imu_window.push_back(*it);
  f.sweep = info_.sweep;
  return f;
}

void
Dataset::fillInfo(const std::string& kind,
                  const std::string& path,
                  SpanWithoutScans span)
{
  info_.kind = kind;
  info_.path = path;
  info_.num_scans = scan_stamps_.size();
  info_.num_gnss = gnss_.size();
  info_.num_imu = imu_.size();
  if (!scan_stamps_.empty()) {
    info_.first_stamp = scan_stamps_.front();
    info_.last_stamp = scan_stamps_.back();
  } else if (span == SpanWithoutScans::Streams && !gnss_.empty()) {
    info_.first_stamp = gnss_.front().stamp;
    info_.last_stamp = gnss_.back().stamp;
  } else if (span == SpanWithoutScans::Streams && !imu_.empty()) {
    info_.first_stamp = imu_.front().stamp;
    info_.last_stamp = imu_.back().stamp;
  }
}

void
Dataset::checkStreamStamps(const std::string& gnss_what,
                           const std::string& imu_what) const
{
  checkMonotonicStamps(gnss_, gnss_what);
  checkMonotonicStamps(imu_, imu_what);
}

} // namespace io
} // namespace pcl_penalty_icp
