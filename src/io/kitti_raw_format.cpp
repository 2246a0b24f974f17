#include <pcl_penalty_icp/io/frame_sync.h>
#include <pcl_penalty_icp/io/kitti_raw_format.h>

#include "text_table.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace pcl_penalty_icp {
namespace io {

using detail::at;
using detail::parseDouble;

namespace {

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
long long
daysFromCivil(long long y, unsigned m, unsigned d)
{
  y -= m <= 2;
  const long long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long long>(doe) - 719468;
}

bool
allDigits(const std::string& s)
{
  if (s.empty())
    return false;
  for (char c : s)
    if (c < '0' || c > '9')
      return false;
  return true;
}

} // namespace

double
parseKittiTimestamp(const std::string& text, const std::string& where)
{
  const auto bad = [&](const std::string& why) {
    return std::runtime_error(where + ": timestamp '" + text + "' " + why
                              + " (expected YYYY-MM-DD HH:MM:SS.fffffffff)");
  };
  // Fixed layout: 0123-56-89 12:45:78[.f...]
  if (text.size() < 19 || text[4] != '-' || text[7] != '-' || text[10] != ' '
      || text[13] != ':' || text[16] != ':')
    throw bad("is malformed");
  const std::string ys = text.substr(0, 4), mos = text.substr(5, 2),
                    ds = text.substr(8, 2), hs = text.substr(11, 2),
                    mis = text.substr(14, 2), ss = text.substr(17, 2);
  for (const auto* s : {&ys, &mos, &ds, &hs, &mis, &ss})
    if (!allDigits(*s))
      throw bad("is malformed");
  const int y = std::stoi(ys), mo = std::stoi(mos), d = std::stoi(ds),
            h = std::stoi(hs), mi = std::stoi(mis), s = std::stoi(ss);
  if (mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 || s > 60)
    throw bad("has a field out of range");
  double frac = 0.0;
  if (text.size() > 19) {
    const std::string f = text.substr(20);
    if (text[19] != '.' || !allDigits(f) || f.size() > 9)
      throw bad("has a malformed fraction");
    frac = std::stoll(f) / std::pow(10.0, static_cast<double>(f.size()));
  }
  const long long days = daysFromCivil(y, mo, d);
  return static_cast<double>(days * 86400LL + h * 3600LL + mi * 60LL + s) + frac;
}

std::vector<double>
readTimestamps(const std::string& path)
{
  std::vector<double> stamps;
  for (const auto& line : detail::readTextLines(path)) {
    const std::string where = at(path, line.number);
    if (line.text.size() >= 19 && line.text[4] == '-')
      stamps.push_back(parseKittiTimestamp(line.text, where));
    else
      stamps.push_back(parseDouble(line.text, where, "timestamp"));
  }
  checkMonotonic(stamps, path);
  return stamps;
}

OxtsRecord
parseOxtsLine(const std::string& line, const std::string& where)
{
  const auto f = detail::splitExactly(line, ' ', 30, where);
  OxtsRecord r;
  for (int k = 0; k < 30; ++k)
    r.fields[k] = parseDouble(f[k], where, "field " + std::to_string(k + 1));
  r.lat = r.fields[0];
  r.lon = r.fields[1];
  r.alt = r.fields[2];
  r.roll = r.fields[3];
  r.pitch = r.fields[4];
  r.yaw = r.fields[5];
  r.pos_accuracy = r.fields[23];
  r.vel_accuracy = r.fields[24];
  try {
    checkGeodetic(Eigen::Vector3d(r.lat, r.lon, r.alt));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  if (r.pos_accuracy < 0)
    throw std::runtime_error(where + ": negative pos_accuracy");
  int* ints[] = {&r.navstat, &r.numsats, &r.posmode, &r.velmode, &r.orimode};
  static const char* names[] = {"navstat", "numsats", "posmode", "velmode", "orimode"};
  for (int k = 0; k < 5; ++k) {
    const double v = r.fields[25 + k];
    if (v != std::floor(v) || std::abs(v) > 1e6)
      throw std::runtime_error(where + ": " + names[k] + " '" + f[25 + k]
                               + "' is not an integer");
    *ints[k] = static_cast<int>(v);
  }
  return r;
}

void
readOxtsFolder(const std::string& oxts_dir,
               std::vector<OxtsRecord>& records,
               std::vector<double>& stamps)
{
  const fs::path data = fs::path(oxts_dir) / "data";
  if (!fs::is_directory(data))
    throw std::runtime_error(data.string() + ": OXTS data folder is missing");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(data))
    if (e.is_regular_file() && e.path().extension() == ".txt")
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw std::runtime_error(data.string() + ": no OXTS records (*.txt)");
  records.clear();
  for (const auto& file : files) {
    const auto lines = detail::readTextLines(file.string());
    if (lines.size() != 1)
      throw std::runtime_error(file.string() + ": expected one OXTS record, found "
                               + std::to_string(lines.size()) + " lines");
    records.push_back(parseOxtsLine(lines[0].text, at(file.string(), lines[0].number)));
  }
  const std::string ts = (fs::path(oxts_dir) / "timestamps.txt").string();
  if (!fs::is_regular_file(ts))
    throw std::runtime_error(ts + ": OXTS timestamps file is missing");
  stamps = readTimestamps(ts);
  if (stamps.size() != records.size())
    throw std::runtime_error(ts + ": " + std::to_string(stamps.size())
                             + " timestamps for " + std::to_string(records.size())
                             + " OXTS records in " + data.string());
}

GnssFix
oxtsToFix(const OxtsRecord& r, double stamp, EnuConverter& enu)
{
  const double s = std::max(r.pos_accuracy, 0.01);
  const Eigen::Matrix3d cov = Eigen::Vector3d(s * s, s * s, 4.0 * s * s).asDiagonal();
  return enu.toFix(stamp,
                   Eigen::Vector3d(r.lat, r.lon, r.alt),
                   cov,
                   gnssStatusFromOxtsPosMode(r.posmode));
}

ImuSample
oxtsToImu(const OxtsRecord& r, double stamp)
{
  ImuSample s;
  s.stamp = stamp;
  s.orientation = Eigen::AngleAxisd(r.yaw, Eigen::Vector3d::UnitZ())
                  * Eigen::AngleAxisd(r.pitch, Eigen::Vector3d::UnitY())
                  * Eigen::AngleAxisd(r.roll, Eigen::Vector3d::UnitX());
  const double deg = M_PI / 180.0;
  s.rpy_stddev << 0.03 * deg, 0.03 * deg, 0.1 * deg;
  return s;
}

Eigen::Isometry3d
readKittiRigidCalib(const std::string& path)
{
  std::vector<double> R, T;
  std::size_t r_line = 0;
  for (const auto& line : detail::readTextLines(path)) {
    const auto colon = line.text.find(':');
    if (colon == std::string::npos)
      continue;
    const std::string key = line.text.substr(0, colon);
    if (key != "R" && key != "T")
      continue;
    const std::string where = at(path, line.number);
    const auto f = detail::splitExactly(
        line.text.substr(colon + 1), ' ', key == "R" ? 9 : 3, where);
    auto& out = key == "R" ? R : T;
    out.clear();
    for (const auto& tok : f)
      out.push_back(parseDouble(tok, where, key));
    if (key == "R")
      r_line = line.number;
  }
  if (R.empty() || T.empty())
    throw std::runtime_error(path + ": missing " + std::string(R.empty() ? "R:" : "T:")
                             + " line");
  Eigen::Matrix3d rot;
  for (int k = 0; k < 9; ++k)
    rot(k / 3, k % 3) = R[k];
  if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm() > 1e-3
      || rot.determinant() < 0)
    throw std::runtime_error(at(path, r_line) + ": R is not a rotation");
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(rot).normalized().toRotationMatrix();
  out.translation() << T[0], T[1], T[2];
  return out;
}

} // namespace io
} // namespace pcl_penalty_icp
