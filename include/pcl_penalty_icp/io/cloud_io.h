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

/** \brief Reads a PCD scan (ASCII or binary) with at least x y z; intensity is read
 * when present (0 otherwise) and `t` fills `point_time` (left empty without it).
 * Throws std::runtime_error naming `path` when the file is missing, its header or
 * data are broken, or x/y/z are missing. */
void loadScanPcd(const std::string& path,
                 pcl::PointCloud<pcl::PointXYZI>& scan,
                 std::vector<float>& point_time);

/** \brief Reads a KITTI velodyne scan: little-endian float32 records x y z
 * reflectance, 16 bytes per point. Throws std::runtime_error naming `path` when the
 * file is missing or its size is not a multiple of 16 bytes (truncated). */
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
