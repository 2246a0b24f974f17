// Fuzzes the KITTI OXTS record and timestamp parsers (a folder of records, one line
// each, and timestamps.txt).
#include <pcl_penalty_icp/io/kitti_raw_format.h>

#include "fuzz_util.h"

#include <stdexcept>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    pcl_penalty_icp::io::parseOxtsLine(text, "fuzz:1");
  } catch (const std::runtime_error&) {
  }
  try {
    pcl_penalty_icp::io::parseKittiTimestamp(text, "fuzz:1");
  } catch (const std::runtime_error&) {
  }
  const std::string path = ppi_fuzz::writeInput("timestamps.txt", data, size);
  try {
    pcl_penalty_icp::io::readTimestamps(path);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
