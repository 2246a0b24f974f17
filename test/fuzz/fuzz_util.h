// Shared by the fuzz targets: the readers take paths, so each input is written to a
// file of this process's own scratch folder first.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace ppi_fuzz {

/** This process's scratch folder (several fuzz jobs may run at once). */
inline const std::filesystem::path&
scratchDir()
{
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path()
                   / ("ppi_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/** Writes `size` bytes to scratchDir()/name and returns the path. */
inline std::string
writeInput(const std::string& name, const std::uint8_t* data, std::size_t size)
{
  const std::string path = (scratchDir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

} // namespace ppi_fuzz
