#include <pcl_penalty_icp/io/frame_sync.h>
#include <pcl_penalty_icp/io/rosbag_dataset.h>

#include "ros_conversions.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {

struct RosbagDataset::Impl
{
  struct ScanRef
  {
    double stamp;        ///< header stamp, s
    ros::Time bag_time;  ///< where the message sits in the bag
    std::size_t ordinal; ///< among the messages of the topic with that bag time
  };
  std::string path;
  mutable std::mutex mutex; ///< rosbag::Bag reads are not thread-safe
  mutable rosbag::Bag bag;
  std::vector<ScanRef> scans;
};

RosbagDataset::RosbagDataset()
: impl_(new Impl)
{}
RosbagDataset::~RosbagDataset() = default;

namespace {

/// The topic to read for `type`: `requested` (must exist with that type) or the only
/// topic of that type ("" when there is none).
std::string
resolveTopic(const std::map<std::string, std::string>& topics,
             const std::string& requested,
             const std::string& type,
             const std::string& bag)
{
  std::string listing;
  for (const auto& [name, t] : topics)
    listing += (listing.empty() ? "" : ", ") + name + " [" + t + "]";
  if (listing.empty())
    listing = "none";
  if (!requested.empty()) {
    const auto it = topics.find(requested);
    if (it == topics.end())
      throw std::runtime_error(bag + ": no topic '" + requested + "' (" + type
                               + ") in the bag; its topics: " + listing);
    if (it->second != type)
      throw std::runtime_error(bag + ": topic '" + requested + "' is " + it->second
                               + ", expected " + type);
    return requested;
  }
  std::vector<std::string> candidates;
  for (const auto& [name, t] : topics)
    if (t == type)
      candidates.push_back(name);
  if (candidates.size() > 1)
    throw std::runtime_error(bag + ": several " + type
                             + " topics, choose one: " + listing);
  return candidates.empty() ? std::string() : candidates.front();
}

std::string
where(const std::string& bag, const std::string& topic, std::size_t k)
{
  return bag + " topic " + topic + " message " + std::to_string(k);
}

} // namespace

RosbagDataset::Ptr
RosbagDataset::open(const std::string& bag_path, const RosbagOptions& options)
{
  Ptr ds(new RosbagDataset);
  Impl& im = *ds->impl_;
  im.path = bag_path;
  try {
    im.bag.open(bag_path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::runtime_error(bag_path + ": cannot open ROS bag: " + e.what());
  }
  std::map<std::string, std::string> topics;
  {
    rosbag::View all(im.bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections())
      topics[c->topic] = c->datatype;
  }
  RosbagOptions& t = ds->topics_;
  t = options;
  t.points_topic
      = resolveTopic(topics, options.points_topic, "sensor_msgs/PointCloud2", bag_path);
  t.gnss_topic
      = resolveTopic(topics, options.gnss_topic, "sensor_msgs/NavSatFix", bag_path);
  t.imu_topic = resolveTopic(topics, options.imu_topic, "sensor_msgs/Imu", bag_path);
  if (t.points_topic.empty() && t.gnss_topic.empty() && t.imu_topic.empty())
    throw std::runtime_error(bag_path
                             + ": no PointCloud2, NavSatFix or Imu topic in the bag");

  try {
    if (!t.points_topic.empty()) {
      rosbag::View view(im.bag, rosbag::TopicQuery(t.points_topic));
      ros::Time last;
      std::size_t ordinal = 0;
      for (const rosbag::MessageInstance& m : view) {
        const auto msg = m.instantiate<sensor_msgs::PointCloud2>();
        ordinal = (!im.scans.empty() && m.getTime() == last) ? ordinal + 1 : 0;
        last = m.getTime();
        im.scans.push_back({detail::stampOf(msg->header, last.toSec()), last, ordinal});
      }
      std::stable_sort(im.scans.begin(),
                       im.scans.end(),
                       [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
      for (const auto& s : im.scans)
        ds->scan_stamps_.push_back(s.stamp);
      checkMonotonic(ds->scan_stamps_,
                     bag_path + " topic " + t.points_topic + " (header stamps)");
    }
    EnuConverter enu;
    if (options.enu_origin)
      enu.setOrigin(*options.enu_origin);
    if (!t.gnss_topic.empty()) {
      rosbag::View view(im.bag, rosbag::TopicQuery(t.gnss_topic));
      std::size_t k = 0;
      for (const rosbag::MessageInstance& m : view) {
        const auto msg = m.instantiate<sensor_msgs::NavSatFix>();
        ds->gnss_.push_back(
            detail::navSatFixToFix(*msg,
                                   detail::stampOf(msg->header, m.getTime().toSec()),
                                   enu,
                                   where(bag_path, t.gnss_topic, k++)));
      }
    }
    if (!t.imu_topic.empty()) {
      rosbag::View view(im.bag, rosbag::TopicQuery(t.imu_topic));
      std::size_t k = 0;
      for (const rosbag::MessageInstance& m : view) {
        const auto msg = m.instantiate<sensor_msgs::Imu>();
        if (auto s
            = detail::imuToSample(*msg,
                                  detail::stampOf(msg->header, m.getTime().toSec()),
                                  where(bag_path, t.imu_topic, k++)))
          ds->imu_.push_back(*s);
      }
      if (ds->imu_.empty() && k > 0)
        throw std::runtime_error(bag_path + " topic " + t.imu_topic
                                 + ": no message carries an orientation");
    }
    const auto byStamp = [](const auto& a, const auto& b) { return a.stamp < b.stamp; };
    std::stable_sort(ds->gnss_.begin(), ds->gnss_.end(), byStamp);
    std::stable_sort(ds->imu_.begin(), ds->imu_.end(), byStamp);
    ds->checkStreamStamps(bag_path + " topic " + t.gnss_topic,
                          bag_path + " topic " + t.imu_topic);
    if (enu.hasOrigin())
      ds->info_.enu_origin_lat_lon_alt = enu.origin();
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(bag_path + ": cannot read ROS bag: " + e.what());
  }

  ds->fillInfo("ROS bag", bag_path);
  return ds;
}

void
RosbagDataset::loadScan(std::size_t i,
                        pcl::PointCloud<pcl::PointXYZI>& scan,
                        std::vector<float>& point_time) const
{
  const Impl& im = *impl_;
  const Impl::ScanRef& ref = im.scans[i];
  std::lock_guard<std::mutex> lock(im.mutex);
  rosbag::View view(
      im.bag, rosbag::TopicQuery(topics_.points_topic), ref.bag_time, ref.bag_time);
  std::size_t k = 0;
  for (const rosbag::MessageInstance& m : view) {
    if (k++ != ref.ordinal)
      continue;
    const auto msg = m.instantiate<sensor_msgs::PointCloud2>();
    detail::pointCloud2ToScan(
        *msg, where(im.path, topics_.points_topic, i), scan, point_time);
    return;
  }
  throw std::runtime_error(im.path + ": scan " + std::to_string(i)
                           + " vanished from the bag");
}

} // namespace io
} // namespace pcl_penalty_icp
