#include <pcl_penalty_icp/mapper/output_folder.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <regex>
#include <stdexcept>
#include <unistd.h>

#include <fcntl.h>
#include <linux/fs.h>
#include <sys/syscall.h>

namespace pcl_penalty_icp {
namespace mapper {

namespace fs = std::filesystem;

namespace {

/// True while process `pid` exists (kill(pid, 0) probes without a signal; EPERM: it
/// exists under another user).
bool
alive(long pid)
{
  return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

/// `inner` is `outer` or lies below it (both canonical).
bool
within(const fs::path& inner, const fs::path& outer)
{
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i)
    if (i == inner.end() || *i != *o)
      return false;
  return true;
}

/// The temporary name of writeFileAtomically: ".<name>.tmp<pid>_<random>".
const std::regex&
atomicTmpName()
{
  static const std::regex r(R"(^\..+\.tmp([0-9]+)_[0-9]+$)");
  return r;
}

/// Exchanges two folders in one step; false when the filesystem cannot.
bool
exchange(const fs::path& a, const fs::path& b)
{
#if defined(SYS_renameat2) && defined(RENAME_EXCHANGE)
  return ::syscall(
             SYS_renameat2, AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE)
         == 0;
#else
  (void)a;
  (void)b;
  return false;
#endif
}

} // namespace

bool
OutputFolder::isOutputName(const std::string& name)
{
  static const std::regex outputs(
      R"(^(map\.pcd|trajectory\.tum|scans\.csv|summary\.txt|sim_[A-Za-z0-9_-]+|bench_real\.(csv|md)|real_[A-Za-z0-9_-]+)$)");
  return std::regex_match(name, outputs) || std::regex_match(name, atomicTmpName());
}

OutputFolder::OutputFolder(const std::string& out,
                           const std::string& dataset,
                           std::ostream& log)
: out_(out)
{
  if (out.empty())
    throw std::runtime_error("--out: empty output folder name");
  std::error_code ec;
  const fs::path out_c = fs::weakly_canonical(fs::absolute(out));
  if (fs::exists(out_c) && !fs::is_directory(out_c))
    throw std::runtime_error("--out " + out + " exists and is not a folder");
  if (!dataset.empty() && fs::exists(dataset)) {
    const fs::path data_c = fs::canonical(dataset);
    if (within(out_c, data_c))
      throw std::runtime_error("--out " + out + " is the dataset " + dataset
                               + " or inside it: the outputs would overwrite or mix "
                                 "with its files; choose a folder outside the dataset");
    if (within(data_c, out_c))
      throw std::runtime_error("--out " + out + " holds the dataset " + dataset
                               + ": replacing the output folder would delete it; "
                                 "choose another output folder");
  }
  if (within(fs::current_path(), out_c))
    throw std::runtime_error("--out " + out
                             + " is the working folder or one of its parents; "
                               "choose a folder below it or elsewhere");
  if (fs::is_directory(out_c)) {
    for (const auto& entry : fs::directory_iterator(out_c)) {
      const std::string name = entry.path().filename().string();
      if (!isOutputName(name))
        throw std::runtime_error("--out " + out + " holds '" + name
                                 + "', which is not an output of this program; a "
                                   "run replaces its output folder as a whole, so "
                                   "give a new or empty folder or a previous run's");
    }
    // Temporary files of an atomic write that was killed.
    std::smatch m;
    for (const auto& entry : fs::directory_iterator(out_c)) {
      const std::string name = entry.path().filename().string();
      if (std::regex_match(name, m, atomicTmpName()) && !alive(std::stol(m[1]))) {
        fs::remove_all(entry.path(), ec);
        log << "removed " << entry.path().string()
            << ", the temporary file of a killed write\n";
      }
    }
  }
  // Temporary folders of killed runs beside it.
  const fs::path parent = out_c.parent_path();
  const std::string tmp_prefix
      = "^"
        + std::regex_replace(
            out_c.filename().string(), std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)");
  const std::regex tmp_name(tmp_prefix + R"(\.tmp-([0-9]+)$)");
  const std::regex old_name(tmp_prefix + R"(\.old-([0-9]+)$)");
  if (fs::is_directory(parent)) {
    std::smatch m;
    for (const auto& entry : fs::directory_iterator(parent)) {
      const std::string name = entry.path().filename().string();
      if (std::regex_match(name, m, tmp_name) && !alive(std::stol(m[1]))) {
        fs::remove_all(entry.path(), ec);
        log << "removed " << entry.path().string()
            << ", the unfinished output of a killed run\n";
      } else if (std::regex_match(name, m, old_name) && !alive(std::stol(m[1]))) {
        if (fs::exists(out_c)) {
          fs::remove_all(entry.path(), ec);
          log << "removed " << entry.path().string()
              << ", the replaced output of a killed run\n";
        } else {
          fs::rename(entry.path(), out_c, ec);
          log << "moved " << entry.path().string() << " back to " << out_c.string()
              << ": a killed run had not finished replacing it\n";
        }
      }
    }
  }
  fs::create_directories(parent);
  tmp_ = out_c.string() + ".tmp-" + std::to_string(::getpid());
  fs::remove_all(tmp_, ec);
  if (!fs::create_directory(tmp_, ec))
    throw std::runtime_error("--out " + out + ": cannot create the temporary folder "
                             + tmp_ + ": " + ec.message());
  out_ = out_c.string();
}

OutputFolder::~OutputFolder()
{
  if (committed_)
    return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void
OutputFolder::commit()
{
  std::error_code ec;
  if (!fs::exists(out_)) {
    fs::rename(tmp_, out_, ec);
  } else if (exchange(tmp_, out_)) {
    // tmp_ now holds the old set.
  } else {
    // Two renames; a kill between them leaves the old set as <out>.old-<pid>, which
    // the next start moves back.
    const std::string old = out_ + ".old-" + std::to_string(::getpid());
    fs::rename(out_, old, ec);
    if (!ec)
      fs::rename(tmp_, out_, ec);
    if (!ec)
      fs::remove_all(old, ec);
    ec.clear();
    committed_ = fs::exists(out_) && !fs::exists(tmp_);
    if (!committed_)
      throw std::runtime_error("cannot move the outputs from " + tmp_ + " to " + out_);
    return;
  }
  if (ec)
    throw std::runtime_error("cannot move the outputs from " + tmp_ + " to " + out_
                             + ": " + ec.message());
  committed_ = true;
  fs::remove_all(tmp_, ec); // the old set, if any
}

} // namespace mapper
} // namespace pcl_penalty_icp
