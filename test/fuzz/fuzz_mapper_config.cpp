// Fuzzes the mapper's YAML configuration loader and its validation.
#include <pcl_penalty_icp/mapper/mapper_config.h>

#include "fuzz_util.h"

#include <stdexcept>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string path = ppi_fuzz::writeInput("config.yaml", data, size);
  try {
    pcl_penalty_icp::mapper::loadMapperConfigYaml(path).validate();
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
