#include "pcd_check.h"

#include <pcl/PCLPointField.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

namespace fs = std::filesystem;

namespace pcl_penalty_icp {
namespace io {
namespace detail {

namespace {

/// A PCD header is a few hundred bytes; one that has no DATA line this far is not one.
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;
/// Caps that keep every size product in 64 bits and refuse absurd layouts.
constexpr std::size_t kMaxFields = 4096;
constexpr std::uint64_t kMaxCount = 1 << 20;
constexpr std::uint64_t kMaxPointSize = 1 << 20;
/// LZF encodes at most 264 bytes in a 3-byte back reference, so no valid stream
/// expands more than 88-fold; an uncompressed size claimed beyond that is a lie.
constexpr std::uint64_t kMaxLzfRatio = 100;
/// PCL's writers stretch files to whole pages (binary_compressed, and binary from a
/// PCLPointCloud2), leaving zeros after the data; no more than this is padding.
constexpr std::uint64_t kMaxPadding = 64 * 1024;

std::runtime_error
broken(const std::string& path, const std::string& why)
{
  return std::runtime_error(path + ": broken PCD file: " + why);
}

std::vector<std::string>
tokens(const std::string& line)
{
  std::vector<std::string> out;
  std::size_t i = 0;
  const char* ws = " \t\r\f\v";
  while (true) {
    i = line.find_first_not_of(ws, i);
    if (i == std::string::npos)
      return out;
    const auto j = line.find_first_of(ws, i);
    out.push_back(line.substr(i, j == std::string::npos ? j : j - i));
    if (j == std::string::npos)
      return out;
    i = j;
  }
}

/// The token with unprintable bytes replaced, cut short, for messages.
std::string
printable(const std::string& s)
{
  std::string out;
  for (char c : s.substr(0, 24))
    out += (c >= 32 && c < 127) ? c : '?';
  return s.size() > 24 ? out + "..." : out;
}

std::uint64_t
parseCount(const std::string& tok, const std::string& path, const std::string& key)
{
  std::uint64_t v = 0;
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (tok.empty() || r.ec != std::errc() || r.ptr != tok.data() + tok.size())
    throw broken(path, key + " '" + printable(tok) + "' is not a non-negative integer");
  return v;
}

bool
isNumber(const char* b, const char* e)
{
  if (b != e && *b == '+')
    ++b;
  double v = 0.0;
  const auto r = std::from_chars(b, e, v);
  return b != e && r.ec == std::errc() && r.ptr == e;
}

/// Counts the values of every ascii data line; the body must hold exactly `points`
/// lines of `values` numbers each.
void
checkAsciiBody(const std::string& body,
               std::uint64_t points,
               std::uint64_t values,
               const std::string& path)
{
  std::uint64_t lines = 0;
  std::size_t pos = 0;
  while (pos < body.size()) {
    auto end = body.find('\n', pos);
    if (end == std::string::npos)
      end = body.size();
    const char* p = body.data() + pos;
    const char* e = body.data() + end;
    pos = end + 1;
    std::uint64_t n = 0;
    bool any = false;
    while (p < e) {
      while (p < e && (*p == ' ' || *p == '\t' || *p == '\r'))
        ++p;
      if (p >= e)
        break;
      const char* q = p;
      while (q < e && *q != ' ' && *q != '\t' && *q != '\r')
        ++q;
      if (!isNumber(p, q))
        throw broken(path,
                     "data line " + std::to_string(lines + 1) + ": value '"
                         + printable(std::string(p, q)) + "' is not a number");
      ++n;
      any = true;
      p = q;
    }
    if (!any)
      continue;
    if (++lines > points)
      throw broken(path, "more data lines than POINTS " + std::to_string(points));
    if (n != values)
      throw broken(path,
                   "data line " + std::to_string(lines) + " has " + std::to_string(n)
                       + " values, the header's fields need " + std::to_string(values));
  }
  if (lines < points)
    throw broken(path,
                 "truncated: " + std::to_string(lines) + " data lines, POINTS says "
                     + std::to_string(points));
}

/// True when the `n` bytes from `offset` are at most kMaxPadding zeros: PCL's page
/// padding, not points that POINTS leaves out.
bool
zeroPadding(std::ifstream& in, std::uint64_t offset, std::uint64_t n)
{
  if (n > kMaxPadding)
    return false;
  std::string tail(static_cast<std::size_t>(n), '\0');
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(tail.data(), static_cast<std::streamsize>(n));
  return static_cast<std::uint64_t>(in.gcount()) == n
         && tail.find_first_not_of('\0') == std::string::npos;
}

} // namespace

PcdLayout
checkPcdFile(const std::string& path)
{
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw std::runtime_error(path + ": cannot open PCD file (not a regular file)");
  const std::uint64_t file_size = fs::file_size(path, ec);
  if (ec)
    throw std::runtime_error(path + ": cannot open PCD file (" + ec.message() + ")");
  if (file_size == 0)
    throw broken(path, "empty file (0 bytes)");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(path + ": cannot open PCD file");
  std::string head(std::min<std::uint64_t>(file_size, kMaxHeaderBytes), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));

  std::map<std::string, std::vector<std::string>> keys;
  std::uint64_t data_offset = 0;
  bool have_data = false;
  std::size_t pos = 0, line_no = 0;
  while (pos < head.size() && !have_data) {
    auto end = head.find('\n', pos);
    const bool last = end == std::string::npos;
    if (last)
      end = head.size();
    const std::string line = head.substr(pos, end - pos);
    pos = last ? end : end + 1;
    ++line_no;
    auto t = tokens(line);
    if (t.empty() || t[0][0] == '#')
      continue;
    std::string key = t[0] == "COLUMNS" ? "FIELDS" : t[0];
    static const char* known[] = {"VERSION",
                                  "FIELDS",
                                  "SIZE",
                                  "TYPE",
                                  "COUNT",
                                  "WIDTH",
                                  "HEIGHT",
                                  "VIEWPOINT",
                                  "POINTS",
                                  "DATA"};
    if (std::find(std::begin(known), std::end(known), key) == std::end(known))
      throw broken(path,
                   keys.empty() ? "not a PCD file (line " + std::to_string(line_no)
                                      + " starts with '" + printable(t[0]) + "')"
                                : "unknown header line " + std::to_string(line_no)
                                      + " '" + printable(t[0]) + "'");
    if (keys.count(key))
      throw broken(path, "header line " + key + " appears twice");
    t.erase(t.begin());
    keys[key] = t;
    if (key == "DATA") {
      have_data = true;
      data_offset = pos;
    }
  }
  if (!have_data)
    throw broken(path,
                 head.size() >= kMaxHeaderBytes
                     ? "no DATA line in the first 64 KB (not a PCD header)"
                     : "the header has no DATA line");
  for (const char* k : {"FIELDS", "SIZE", "TYPE", "WIDTH", "POINTS"})
    if (!keys.count(k))
      throw broken(path, std::string("the header has no ") + k + " line");

  const auto& names = keys["FIELDS"];
  if (names.empty() || names.size() > kMaxFields)
    throw broken(path, "FIELDS lists " + std::to_string(names.size()) + " fields");
  std::vector<PcdField> fields(names.size());
  for (const char* k : {"SIZE", "TYPE", "COUNT"})
    if (keys.count(k) && keys[k].size() != names.size())
      throw broken(path,
                   std::string(k) + " has " + std::to_string(keys[k].size())
                       + " entries for " + std::to_string(names.size()) + " FIELDS");
  std::uint64_t point_size = 0, values = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    PcdField& f = fields[i];
    f.name = names[i];
    f.size = parseCount(keys["SIZE"][i], path, "SIZE of " + printable(f.name));
    const std::string& type = keys["TYPE"][i];
    f.type = type.size() == 1 ? type[0] : '?';
    if (keys.count("COUNT"))
      f.count = parseCount(keys["COUNT"][i], path, "COUNT of " + printable(f.name));
    const bool ok_size = f.size == 1 || f.size == 2 || f.size == 4 || f.size == 8;
    if ((f.type != 'I' && f.type != 'U' && f.type != 'F') || !ok_size
        || (f.type == 'F' && f.size < 4))
      throw broken(path,
                   "field '" + printable(f.name) + "' has TYPE '" + printable(type)
                       + "' SIZE " + std::to_string(f.size)
                       + " (expected I/U of 1, 2, 4, 8 bytes or F of 4, 8)");
    if (f.count < 1 || f.count > kMaxCount)
      throw broken(path,
                   "field '" + printable(f.name) + "' has COUNT "
                       + std::to_string(f.count));
    f.offset = point_size;
    point_size += f.size * f.count;
    values += f.count;
  }
  if (point_size > kMaxPointSize)
    throw broken(path, "a point of " + std::to_string(point_size) + " bytes");
  for (const char* axis : {"x", "y", "z"}) {
    const auto it = std::find_if(fields.begin(), fields.end(), [&](const PcdField& f) {
      return f.name == axis;
    });
    if (it == fields.end())
      throw std::runtime_error(path + ": PCD has no field '" + axis + "'");
    if (it->type != 'F' || it->count != 1)
      throw broken(path,
                   std::string("field '") + axis
                       + "' is not one float32 or float64 value (TYPE "
                       + std::string(1, it->type) + ", COUNT "
                       + std::to_string(it->count) + ")");
  }

  PcdLayout out;
  out.point_size = point_size;
  out.fields = fields;
  out.data_offset = data_offset;
  const std::uint64_t width
      = parseCount(keys["WIDTH"].empty() ? "" : keys["WIDTH"][0], path, "WIDTH");
  const std::uint64_t height
      = keys.count("HEIGHT") ? parseCount(
            keys["HEIGHT"].empty() ? "" : keys["HEIGHT"][0], path, "HEIGHT")
                             : 1;
  out.points
      = parseCount(keys["POINTS"].empty() ? "" : keys["POINTS"][0], path, "POINTS");
  out.width = width;
  out.height = height;
  if (width > UINT32_MAX || height > UINT32_MAX || out.points != width * height)
    throw broken(path,
                 "POINTS " + std::to_string(out.points) + " is not WIDTH "
                     + std::to_string(width) + " x HEIGHT " + std::to_string(height));
  out.data = keys["DATA"].empty() ? "" : keys["DATA"][0];

  // Sizes below stay far from 2^64: points < 2^64 / 2^20 is checked first.
  if (out.points > (UINT64_MAX >> 21))
    throw broken(path, "POINTS " + std::to_string(out.points) + " is absurd");
  const std::uint64_t body = file_size - std::min(file_size, data_offset);
  const std::uint64_t need = out.points * point_size;
  if (out.data == "binary") {
    if (body < need)
      throw broken(path,
                   "truncated: " + std::to_string(body)
                       + " bytes of binary data, POINTS " + std::to_string(out.points)
                       + " x " + std::to_string(point_size) + " bytes per point needs "
                       + std::to_string(need));
    if (body > need && !zeroPadding(in, data_offset + need, body - need))
      throw broken(path,
                   std::to_string(body) + " bytes of binary data but POINTS "
                       + std::to_string(out.points) + " x " + std::to_string(point_size)
                       + " bytes per point is " + std::to_string(need)
                       + ": POINTS does not describe the data");
  } else if (out.data == "binary_compressed") {
    if (body < 8)
      throw broken(path, "binary_compressed data has no size words (truncated)");
    unsigned char words[8];
    in.clear();
    in.seekg(static_cast<std::streamoff>(data_offset));
    in.read(reinterpret_cast<char*>(words), 8);
    if (in.gcount() != 8)
      throw broken(path, "cannot read the binary_compressed size words");
    std::uint64_t compressed = 0, uncompressed = 0;
    for (int k = 3; k >= 0; --k) {
      compressed = (compressed << 8) | words[k];
      uncompressed = (uncompressed << 8) | words[4 + k];
    }
    // PCL pads what it writes to whole pages; more than that is not padding.
    if (compressed + 8 > body || body - compressed - 8 > kMaxPadding)
      throw broken(path,
                   "binary_compressed data says " + std::to_string(compressed)
                       + " compressed bytes, the file holds "
                       + std::to_string(body - 8));
    out.compressed = compressed;
    if (uncompressed != need)
      throw broken(path,
                   "binary_compressed data says " + std::to_string(uncompressed)
                       + " bytes uncompressed, POINTS " + std::to_string(out.points)
                       + " x " + std::to_string(point_size) + " bytes per point is "
                       + std::to_string(need));
    if (uncompressed > kMaxLzfRatio * compressed)
      throw broken(path,
                   "binary_compressed data claims " + std::to_string(uncompressed)
                       + " bytes from " + std::to_string(compressed)
                       + " compressed (more than LZF can expand)");
  } else if (out.data == "ascii") {
    std::string text(static_cast<std::size_t>(body), '\0');
    in.clear();
    in.seekg(static_cast<std::streamoff>(data_offset));
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<std::size_t>(in.gcount()));
    checkAsciiBody(text, out.points, values, path);
  } else {
    throw broken(path,
                 "DATA '" + printable(out.data)
                     + "' is not ascii, binary or binary_compressed");
  }
  return out;
}

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
