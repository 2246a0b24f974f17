/**
 * \file cloud_io.h
 * \brief Point cloud files: scans as binary PCD with an optional per-point time field,
 *        and map/cloud writers for pcl_viewer (binary PCD, normals kept) and
 *        CloudCompare/MeshLab (binary PLY). Every write is atomic.
 */
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief Writes a scan as binary PCD with fields x y z intensity, plus a float field
 * `t` (s from the scan stamp) when `point_time` is not empty; `point_time` must then
 * have one entry per point. An empty scan is written as a valid empty PCD.
 * Throws std::runtime_error naming `path`. */
void saveScanPcd(const std::string& path,
                 const pcl::PointCloud<pcl::PointXYZI>& scan,
                 const std::vector<float>& point_time = {});

/// Largest |x|, |y| or |z| a scan (sensor frame) may hold: 10 km, far beyond any
/// lidar's range, so a coordinate past it is garbage (random bytes, 1e30), not a
/// point.
constexpr double kMaxScanCoordinate = 1e4;
/// Largest |x|, |y| or |z| any cloud may hold: a map in UTM coordinates (northing
/// below 10 000 km) still fits; float32 has no centimetres left beyond it.
constexpr double kMaxCloudCoordinate = 1e7;

/** \brief Reads a PCD file (ascii, binary or binary_compressed) after checking it: the
 * header must be consistent (SIZE/TYPE/COUNT per field, POINTS = WIDTH * HEIGHT,
 * x y z float32 or float64, converted), and the body must hold exactly what the
 * header says (file size for binary, less PCL's zero page padding, the compressed
 * sizes for binary_compressed, checked before anything is allocated, lines and
 * values for ascii). Fields of any numeric type are converted. intensity is read
 * when present (0 otherwise); the first of `t`, `time`, `timestamp` and `offset_time`
 * fills `point_time` (s from the stamp; an integral field is taken as ns, as Ouster
 * writes it; left empty without one). NaN coordinates are kept (PCL's invalid
 * point); infinite ones or ones beyond `max_abs_coordinate` are refused. The body is
 * read from the checked header here, not handed to pcl::PCDReader, whose own header
 * parser crashed on files these checks accept.
 * Throws std::runtime_error naming `path`: "<path>: broken PCD file: <reason>", or
 * "<path>: PCD has no field 'x'". */
void loadPcdChecked(const std::string& path,
                    double max_abs_coordinate,
                    pcl::PointCloud<pcl::PointXYZI>& scan,
                    std::vector<float>& point_time);

/** \brief A scan: loadPcdChecked with kMaxScanCoordinate. */
void loadScanPcd(const std::string& path,
                 pcl::PointCloud<pcl::PointXYZI>& scan,
                 std::vector<float>& point_time);

/** \brief Any cloud (a map, a registration input): loadPcdChecked with
 * kMaxCloudCoordinate, x y z only. */
void loadCloudPcd(const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud);

/** \brief Reads a KITTI velodyne scan: little-endian float32 records x y z
 * reflectance, 16 bytes per point. Throws std::runtime_error naming `path` when the
 * file is missing, its size is not a multiple of 16 bytes (truncated), a value is not
 * finite (.bin has no invalid-point marker) or a coordinate is beyond
 * kMaxScanCoordinate (a file of random bytes is refused, not registered). */
void loadKittiBin(const std::string& path, pcl::PointCloud<pcl::PointXYZI>& scan);

/** \brief Writes a scan in the KITTI .bin layout, atomically. */
void saveKittiBin(const std::string& path, const pcl::PointCloud<pcl::PointXYZI>& scan);

/** \brief Reads a scan by extension: `.bin` (KITTI) or `.pcd`; throws otherwise. */
void loadScanFile(const std::string& path,
                  pcl::PointCloud<pcl::PointXYZI>& scan,
                  std::vector<float>& point_time);

/** \brief Writes any PCL cloud as binary PCD, every field of PointT kept (normals,
 * curvature, intensity...). Instantiated for PointXYZ, PointXYZI, PointNormal and
 * PointXYZINormal. Throws std::runtime_error naming `path`. */
template <typename PointT>
void savePcdBinary(const std::string& path, const pcl::PointCloud<PointT>& cloud);

/** \brief Writes a binary little-endian PLY (pcl::io::savePLYFileBinary) with every
 * field of PointT; same instantiations as savePcdBinary. */
template <typename PointT>
void savePlyBinary(const std::string& path, const pcl::PointCloud<PointT>& cloud);

} // namespace io
} // namespace pcl_penalty_icp
