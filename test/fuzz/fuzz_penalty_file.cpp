// Fuzzes the penalty file reader and the penalties built from its records.
#include <pcl_penalty_icp/io/penalty_file.h>
#include <pcl_penalty_icp/penalty.h>

#include "fuzz_util.h"

#include <stdexcept>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string path = ppi_fuzz::writeInput("penalties.txt", data, size);
  try {
    for (const auto& r : pcl_penalty_icp::io::readPenaltyFile(path))
      pcl_penalty_icp::Penalty(r.point_map, r.point_scan, r.covariance);
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
