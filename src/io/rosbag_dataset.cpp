#include <pcl_penalty_icp/io/frame_sync.h>
#include <pcl_penalty_icp/io/rosbag_dataset.h>

#include "ros_conversions.h"
#include "ros_wire.h"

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

/// The message of m, deserialized only after its wire bytes were checked (ros_wire.h):
/// a wrong MD5 sum or a lying length is an error naming `at`, not a null pointer or a
/// 4 GB allocation.
template <typename T>
T
readChecked(const rosbag::MessageInstance& m, const std::string& at)
{
  if (!m.isType<T>())
    throw std::runtime_error(
        at + ": a " + m.getDataType() + " with MD5 sum " + m.getMD5Sum() + ", not the "
        + ros::message_traits::DataType<T>::value() + " definition this reader knows");
  std::vector<std::uint8_t> bytes(m.size());
  ros::serialization::OStream out(bytes.data(),
                                  static_cast<std::uint32_t>(bytes.size()));
  m.write(out);
  return detail::deserializeChecked<T>(bytes.data(), bytes.size(), at);
}

/// Rethrows the error in flight from librosbag or roscpp (BagException and
/// StreamOverrunException are ros::Exceptions) or a bad_alloc as a runtime_error
/// naming the bag; the project's own errors name it already.
[[noreturn]] void
rethrowNamed(const std::string& bag)
{
  try {
    throw;
  } catch (const ros::Exception& e) {
    throw std::runtime_error(bag + ": cannot read ROS bag: " + e.what());
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(bag + ": cannot read ROS bag: out of memory");
  }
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
        const auto msg = readChecked<sensor_msgs::PointCloud2>(
            m, where(bag_path, t.points_topic, im.scans.size()));
        ordinal = (!im.scans.empty() && m.getTime() == last) ? ordinal + 1 : 0;
        last = m.getTime();
        im.scans.push_back({detail::stampOf(msg.header, last.toSec()), last, ordinal});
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
        const std::string at = where(bag_path, t.gnss_topic, k++);
        const auto msg = readChecked<sensor_msgs::NavSatFix>(m, at);
        ds->gnss_.push_back(detail::navSatFixToFix(
            msg, detail::stampOf(msg.header, m.getTime().toSec()), enu, at));
      }
    }
    if (!t.imu_topic.empty()) {
      rosbag::View view(im.bag, rosbag::TopicQuery(t.imu_topic));
      std::size_t k = 0;
      for (const rosbag::MessageInstance& m : view) {
        const std::string at = where(bag_path, t.imu_topic, k++);
        const auto msg = readChecked<sensor_msgs::Imu>(m, at);
        if (auto s = detail::imuToSample(
                msg, detail::stampOf(msg.header, m.getTime().toSec()), at))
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
  } catch (const ros::Exception&) {
    rethrowNamed(bag_path);
  } catch (const std::bad_alloc&) {
    rethrowNamed(bag_path);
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
    const std::string at = where(im.path, topics_.points_topic, i);
    try {
      detail::pointCloud2ToScan(
          readChecked<sensor_msgs::PointCloud2>(m, at), at, scan, point_time);
    } catch (const ros::Exception&) {
      rethrowNamed(im.path);
    } catch (const std::bad_alloc&) {
      rethrowNamed(im.path);
    }
    return;
  }
  throw std::runtime_error(im.path + ": scan " + std::to_string(i)
                           + " vanished from the bag");
}

} // namespace io
} // namespace pcl_penalty_icp
