// Helpers shared by the io tests: scratch folders and exception messages.
#pragma once

#include <filesystem>
#include <functional>
#include <random>
#include <string>

namespace ppi_test {

/** A new, empty folder under the system temp dir: ppi_<prefix>_<name>_<random>. */
inline std::filesystem::path
freshTempDir(const std::string& prefix, const std::string& name)
{
  const std::filesystem::path dir
      = std::filesystem::temp_directory_path()
        / ("ppi_" + prefix + "_" + name + "_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  return dir;
}

/** The message of the exception `f` throws, or "<no exception>". */
inline std::string
errorOf(const std::function<void()>& f)
{
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "<no exception>";
}

} // namespace ppi_test
