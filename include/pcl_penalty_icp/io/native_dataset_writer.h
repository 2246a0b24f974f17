/**
 * \file native_dataset_writer.h
 * \brief Writer of the native dataset format (layout in native_format.h).
 */
#pragma once

#include <pcl_penalty_icp/io/native_format.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <memory>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief Incremental writer: open, add scans one by one (they are not kept in
 * memory), then finish() writes the streams and the manifest. The manifest is
 * written last, so a folder without one is an unfinished dataset. */
class NativeDatasetWriter
{
public:
  /** \brief Creates DIR (and DIR/scans). Throws std::runtime_error on failure. */
  explicit NativeDatasetWriter(const std::string& dir);
  ~NativeDatasetWriter();
  NativeDatasetWriter(const NativeDatasetWriter&) = delete;
  NativeDatasetWriter& operator=(const NativeDatasetWriter&) = delete;

  /** \brief Writes one scan as binary PCD (x y z intensity, plus t when point_time is
   * not empty). Stamps must increase. */
  void addScan(double stamp,
               const pcl::PointCloud<pcl::PointXYZI>& scan,
               const std::vector<float>& point_time = {});

  /** \brief Writes gnss.csv, imu.csv, groundtruth.tum and manifest.yaml. */
  void finish(const NativeDatasetContent& content);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace io
} // namespace pcl_penalty_icp
