// Fuzzes the native dataset's manifest.yaml, in a dataset folder whose streams are
// empty (only their header rows).
#include <pcl_penalty_icp/io/native_dataset_reader.h>
#include <pcl_penalty_icp/io/native_format.h>

#include "fuzz_util.h"

#include <fstream>
#include <stdexcept>

namespace native = pcl_penalty_icp::io::native;

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  static const bool ready = [] {
    std::ofstream(ppi_fuzz::scratchDir() / native::kScans)
        << native::kScansHeader << "\n";
    std::ofstream(ppi_fuzz::scratchDir() / native::kGnss)
        << native::kGnssHeader << "\n";
    std::ofstream(ppi_fuzz::scratchDir() / native::kImu) << native::kImuHeader << "\n";
    return true;
  }();
  (void)ready;
  ppi_fuzz::writeInput(native::kManifest, data, size);
  try {
    pcl_penalty_icp::io::NativeDataset::open(ppi_fuzz::scratchDir().string());
  } catch (const std::runtime_error&) {
  }
  return 0;
}
