// Reads a PCD body from the layout checkPcdFile accepted, into a point-major blob.
#include "pcd_check.h"

#include <pcl/PCLPointField.h>
#include <pcl/io/lzf.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

namespace {

std::runtime_error
broken(const std::string& path, const std::string& why)
{
  return std::runtime_error(path + ": broken PCD file: " + why);
}

std::uint8_t
pclType(const PcdField& f)
{
  using F = pcl::PCLPointField;
  if (f.type == 'F')
    return f.size == 4 ? F::FLOAT32 : F::FLOAT64;
  const bool s = f.type == 'I';
  switch (f.size) {
  case 1:
    return s ? F::INT8 : F::UINT8;
  case 2:
    return s ? F::INT16 : F::UINT16;
  case 4:
    return s ? F::INT32 : F::UINT32;
  default:
    return s ? F::INT64 : F::UINT64;
  }
}

/// Reads `n` bytes at `offset`; the file is checked, so fewer means it changed since.
std::vector<std::uint8_t>
readBytes(std::ifstream& in,
          std::uint64_t offset,
          std::uint64_t n,
          const std::string& path)
{
  std::vector<std::uint8_t> out(static_cast<std::size_t>(n));
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n));
  if (static_cast<std::uint64_t>(in.gcount()) != n)
    throw broken(path, "the file got shorter while it was read");
  return out;
}

/// binary_compressed stores each field's values of all points together (field-major);
/// the blob wants each point's fields together (point-major).
void
interleave(const std::vector<std::uint8_t>& columns,
           const PcdLayout& layout,
           std::vector<std::uint8_t>& data)
{
  std::uint64_t column = 0;
  for (const PcdField& f : layout.fields) {
    const std::uint64_t bytes = f.size * f.count;
    for (std::uint64_t i = 0; i < layout.points; ++i)
      std::memcpy(data.data() + i * layout.point_size + f.offset,
                  columns.data() + column + i * bytes,
                  static_cast<std::size_t>(bytes));
    column += layout.points * bytes;
  }
}

/// Stores `v` as a value of type T: integers clamped to T's range (NaN as 0), floats
/// beyond float32's range as +-inf, so that no conversion is undefined.
template <typename T>
void
store(double v, std::uint8_t* dst)
{
  T out;
  if constexpr (std::is_integral_v<T>) {
    using L = std::numeric_limits<T>;
    out = std::isnan(v)                        ? T(0)
          : v <= static_cast<double>(L::min()) ? L::min()
          : v >= static_cast<double>(L::max()) ? L::max()
                                               : static_cast<T>(v);
  } else if constexpr (std::is_same_v<T, float>) {
    const double m = std::numeric_limits<float>::max();
    out = std::isnan(v) ? std::numeric_limits<float>::quiet_NaN()
          : v > m       ? std::numeric_limits<float>::infinity()
          : v < -m      ? -std::numeric_limits<float>::infinity()
                        : static_cast<float>(v);
  } else {
    out = v;
  }
  std::memcpy(dst, &out, sizeof(T));
}

void
storeAs(const PcdField& f, double v, std::uint8_t* dst)
{
  const bool s = f.type == 'I';
  if (f.type == 'F')
    return f.size == 4 ? store<float>(v, dst) : store<double>(v, dst);
  switch (f.size) {
  case 1:
    return s ? store<std::int8_t>(v, dst) : store<std::uint8_t>(v, dst);
  case 2:
    return s ? store<std::int16_t>(v, dst) : store<std::uint16_t>(v, dst);
  case 4:
    return s ? store<std::int32_t>(v, dst) : store<std::uint32_t>(v, dst);
  default:
    return s ? store<std::int64_t>(v, dst) : store<std::uint64_t>(v, dst);
  }
}

/// Parses the checked ascii body: `points` lines of one number per value, each stored
/// in its field's declared type, point-major as binary data is (the checker already
/// proved every token is a number and every count).
void
parseAscii(const std::string& text,
           const PcdLayout& layout,
           std::vector<std::uint8_t>& data,
           const std::string& path)
{
  // Where the k-th value of a point goes, and as what.
  std::vector<std::pair<const PcdField*, std::uint64_t>> slots;
  for (const PcdField& f : layout.fields)
    for (std::uint64_t c = 0; c < f.count; ++c)
      slots.emplace_back(&f, f.offset + c * f.size);
  const std::uint64_t values = slots.size();
  std::uint64_t k = 0;
  const std::uint64_t total = layout.points * values;
  const char* p = text.data();
  const char* e = text.data() + text.size();
  while (p < e) {
    while (p < e && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n'))
      ++p;
    if (p >= e)
      break;
    const char* q = p;
    while (q < e && *q != ' ' && *q != '\t' && *q != '\r' && *q != '\n')
      ++q;
    const char* b = (*p == '+') ? p + 1 : p;
    double v = 0.0;
    const auto r = std::from_chars(b, q, v);
    if (r.ec != std::errc() || r.ptr != q || k >= total)
      throw broken(path, "the file changed while it was read");
    const auto& [field, offset] = slots[k % values];
    storeAs(*field, v, data.data() + (k / values) * layout.point_size + offset);
    ++k;
    p = q;
  }
  if (k != total)
    throw broken(path, "the file changed while it was read");
}

} // namespace

pcl::PCLPointCloud2
readPcdBody(const std::string& path, const PcdLayout& layout)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(path + ": cannot open PCD file");
  pcl::PCLPointCloud2 blob;
  blob.width = static_cast<std::uint32_t>(layout.width);
  blob.height = static_cast<std::uint32_t>(layout.height);
  blob.is_dense = false;
  for (const PcdField& f : layout.fields) {
    pcl::PCLPointField pf;
    pf.name = f.name;
    pf.datatype = pclType(f);
    pf.count = static_cast<std::uint32_t>(f.count);
    pf.offset = static_cast<std::uint32_t>(f.offset);
    blob.fields.push_back(pf);
  }
  const std::uint64_t step = layout.point_size;
  // The layout's caps keep step <= 8 * 2^20 and points * step far from 2^64.
  blob.point_step = static_cast<std::uint32_t>(step);
  blob.row_step = static_cast<std::uint32_t>(std::min<std::uint64_t>(
      step * layout.width, std::numeric_limits<std::uint32_t>::max()));
  const std::uint64_t need = layout.points * layout.point_size;
  if (layout.data == "binary") {
    blob.data = readBytes(in, layout.data_offset, need, path);
  } else if (layout.data == "binary_compressed") {
    blob.data.assign(static_cast<std::size_t>(need), 0);
    if (need > 0) {
      const auto lzf = readBytes(in, layout.data_offset + 8, layout.compressed, path);
      std::vector<std::uint8_t> columns(static_cast<std::size_t>(need));
      // Sizes fit 32 bits: the header's size words are 32-bit and were checked.
      const unsigned got = pcl::lzfDecompress(lzf.data(),
                                              static_cast<unsigned>(lzf.size()),
                                              columns.data(),
                                              static_cast<unsigned>(columns.size()));
      if (got != need)
        throw broken(path,
                     "the LZF stream of the binary_compressed data is corrupt ("
                         + std::to_string(got) + " of " + std::to_string(need)
                         + " bytes decompressed)");
      interleave(columns, layout, blob.data);
    }
  } else {
    in.seekg(0, std::ios::end);
    const std::uint64_t size = static_cast<std::uint64_t>(in.tellg());
    const std::uint64_t body = size - std::min(size, layout.data_offset);
    in.clear();
    std::string text(static_cast<std::size_t>(body), '\0');
    in.seekg(static_cast<std::streamoff>(layout.data_offset));
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<std::size_t>(in.gcount()));
    blob.data.assign(static_cast<std::size_t>(need), 0);
    parseAscii(text, layout, blob.data, path);
  }
  return blob;
}

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
