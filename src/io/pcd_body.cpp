// Reads a PCD body from the layout checkPcdFile accepted, into a point-major blob.
#include "pcd_check.h"

#include <pcl/PCLPointField.h>
#include <pcl/io/lzf.h>

#include <charconv>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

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

/// Parses the checked ascii body: `points` lines of one number per value, stored as
/// float64 (the checker already proved every token is a number and every count).
void
parseAscii(const std::string& text,
           const PcdLayout& layout,
           std::uint64_t values,
           std::vector<std::uint8_t>& data,
           const std::string& path)
{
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
    std::memcpy(data.data() + 8 * k, &v, 8);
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
  const bool ascii = layout.data == "ascii";
  std::uint64_t values = 0;
  for (const PcdField& f : layout.fields) {
    pcl::PCLPointField pf;
    pf.name = f.name;
    pf.datatype = ascii ? std::uint8_t{pcl::PCLPointField::FLOAT64} : pclType(f);
    pf.count = static_cast<std::uint32_t>(f.count);
    pf.offset = static_cast<std::uint32_t>(ascii ? 8 * values : f.offset);
    blob.fields.push_back(pf);
    values += f.count;
  }
  const std::uint64_t step = ascii ? 8 * values : layout.point_size;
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
    blob.data.assign(static_cast<std::size_t>(layout.points * step), 0);
    parseAscii(text, layout, values, blob.data, path);
  }
  return blob;
}

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
