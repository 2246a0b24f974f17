// Fuzzes the KITTI .bin scan reader.
#include <pcl_penalty_icp/io/cloud_io.h>

#include "fuzz_util.h"

#include <stdexcept>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string path = ppi_fuzz::writeInput("input.bin", data, size);
  pcl::PointCloud<pcl::PointXYZI> scan;
  try {
    pcl_penalty_icp::io::loadKittiBin(path, scan);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
