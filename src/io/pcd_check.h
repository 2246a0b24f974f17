/**
 * \file pcd_check.h
 * \brief Private: the checks a PCD file passes, the reading of its body from the
 * checked layout, and the conversion of the blob into a scan (any numeric field type).
 *
 * The body is read here, not by pcl::PCDReader: PCL's reader parses the header again by
 * rules of its own, and on headers that pass these checks but that it reads differently
 * it has crashed (found by fuzzing). Reading from the one checked layout means nothing
 * malformed reaches library code.
 */
#pragma once

#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {
namespace detail {

/** \brief One field of a checked PCD header. */
struct PcdField
{
  std::string name;
  std::uint64_t size = 0;   ///< bytes of one value: 1, 2, 4 or 8
  char type = 0;            ///< 'I', 'U' or 'F'
  std::uint64_t count = 1;  ///< values per point
  std::uint64_t offset = 0; ///< bytes from the start of a point
};

/** \brief What the header of a checked PCD says. */
struct PcdLayout
{
  std::uint64_t width = 0;
  std::uint64_t height = 1;
  std::uint64_t points = 0;      ///< POINTS (= WIDTH * HEIGHT)
  std::uint64_t point_size = 0;  ///< bytes per point, sum of SIZE * COUNT
  std::string data;              ///< ascii, binary or binary_compressed
  std::vector<PcdField> fields;  ///< in the header's order, offsets packed
  std::uint64_t data_offset = 0; ///< bytes from the file's start to the body
  std::uint64_t compressed = 0;  ///< binary_compressed: LZF bytes after the size words
};

/** \brief Checks the header of the PCD file `path` and that its body holds exactly
 * what the header says (file size for binary, with up to 64 KB of the zero padding
 * PCL's writers leave, the LZF sizes for binary_compressed,
 * lines and values for ascii), reading no more than the header and the body's sizes.
 * x, y and z must be float32 or float64 fields of count 1. Throws
 * std::runtime_error "<path>: broken PCD file: <reason>". */
PcdLayout checkPcdFile(const std::string& path);

/** \brief Reads the body of the PCD file `path`, which checkPcdFile accepted as
 * `layout`, into a point-major blob: binary as it is, binary_compressed decompressed
 * (pcl::lzfDecompress) and its field-major columns interleaved, ascii parsed into
 * each field's declared type (integers clamped to its range). Throws std::runtime_error
 * naming `path` when the file changed under it or its LZF stream is corrupt. */
pcl::PCLPointCloud2 readPcdBody(const std::string& path, const PcdLayout& layout);

/** \brief Fills `scan` (x y z, intensity when present, else 0) and `point_time` (the
 * first of the fields `t`, `time`, `timestamp`, `offset_time`: s when floating point,
 * ns when integral; empty without one) from a blob, converting any numeric field type.
 * NaN coordinates (PCL's invalid point) are kept; an infinite coordinate, or one beyond
 * `max_abs_coordinate`, throws naming `path` and the point index. */
void blobToScan(const pcl::PCLPointCloud2& blob,
                const std::string& path,
                double max_abs_coordinate,
                pcl::PointCloud<pcl::PointXYZI>& scan,
                std::vector<float>& point_time);

} // namespace detail
} // namespace io
} // namespace pcl_penalty_icp
