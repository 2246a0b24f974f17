// Fuzzes the native dataset's CSV streams (gnss.csv, imu.csv) and the TUM trajectory
// reader: the same bytes go to each.
#include <pcl_penalty_icp/io/trajectory_io.h>

#include "fuzz_util.h"
#include "native_csv.h"

#include <stdexcept>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string path = ppi_fuzz::writeInput("stream.csv", data, size);
  try {
    pcl_penalty_icp::io::detail::readGnssCsv(path);
  } catch (const std::runtime_error&) {
  }
  try {
    pcl_penalty_icp::io::detail::readImuCsv(path);
  } catch (const std::runtime_error&) {
  }
  try {
    pcl_penalty_icp::io::readTum(path);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
