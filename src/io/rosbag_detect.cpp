// Parts of RosbagDataset that need no librosbag: detection, and the reader's
// absence when the library was built without it.
#include <pcl_penalty_icp/io/rosbag_dataset.h>

#include <fstream>
#include <stdexcept>

namespace pcl_penalty_icp {
namespace io {

bool
RosbagDataset::looksLike(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  char magic[13] = {};
  in.read(magic, 12);
  return in.gcount() == 12 && std::string(magic) == "#ROSBAG V2.0";
}

bool
RosbagDataset::available()
{
#ifdef PCL_PENALTY_ICP_HAS_ROSBAG
  return true;
#else
  return false;
#endif
}

#ifndef PCL_PENALTY_ICP_HAS_ROSBAG
struct RosbagDataset::Impl
{
};

RosbagDataset::RosbagDataset() = default;
RosbagDataset::~RosbagDataset() = default;

void
RosbagDataset::loadScan(std::size_t,
                        pcl::PointCloud<pcl::PointXYZI>&,
                        std::vector<float>&) const
{
  throw std::runtime_error("RosbagDataset: built without ROS bag support");
}

RosbagDataset::Ptr
RosbagDataset::open(const std::string& bag_path, const RosbagOptions&)
{
  throw std::runtime_error(
      bag_path
      + ": pcl_penalty_icp was built without ROS bag support "
        "(install librosbag-dev and libsensor-msgs-dev, reconfigure)");
}
#endif

} // namespace io
} // namespace pcl_penalty_icp
