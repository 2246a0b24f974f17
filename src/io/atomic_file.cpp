#include <pcl_penalty_icp/io/atomic_file.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <unistd.h>

namespace pcl_penalty_icp {
namespace io {

void
writeFileAtomically(const std::string& path,
                    const std::function<void(const std::string& tmp_path)>& write)
{
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::random_device rd;
  const std::string tmp
      = (target.parent_path()
         / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()) + "_"
            + std::to_string(rd())))
            .string();
  try {
    write(tmp);
    if (!fs::exists(tmp))
      throw std::runtime_error("nothing was written");
    fs::rename(tmp, target);
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path + ": " + e.what());
  }
}

void
writeTextAtomically(const std::string& path, const std::string& text)
{
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error("cannot open " + tmp);
    out << text;
    out.flush();
    if (!out)
      throw std::runtime_error("write to " + tmp + " failed");
  });
}

} // namespace io
} // namespace pcl_penalty_icp
