// Fuzzes the checked PCD reader (header and body checks, then PCL's reader).
#include <pcl_penalty_icp/io/cloud_io.h>

#include "fuzz_util.h"

#include <stdexcept>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string path = ppi_fuzz::writeInput("input.pcd", data, size);
  pcl::PointCloud<pcl::PointXYZI> scan;
  std::vector<float> t;
  try {
    pcl_penalty_icp::io::loadScanPcd(path, scan, t);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
