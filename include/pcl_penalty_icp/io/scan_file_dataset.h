/**
 * \file scan_file_dataset.h
 * \brief The part the file-based readers share: one scan file per scan.
 */
#pragma once

#include <pcl_penalty_icp/io/dataset.h>

#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief A Dataset whose scan i is the file scan_files_[i], read in frame(). */
class ScanFileDataset : public Dataset
{
protected:
  /** \brief How the scan files are parsed. */
  enum class ScanFormat {
    ByExtension, ///< `.bin` as KITTI velodyne, `.pcd` as PCD (loadScanFile)
    Pcd          ///< always PCD, whatever the name (loadScanPcd)
  };

  explicit ScanFileDataset(ScanFormat format)
  : format_(format)
  {}

  void loadScan(std::size_t i,
                pcl::PointCloud<pcl::PointXYZI>& scan,
                std::vector<float>& point_time) const override;

  std::vector<std::string> scan_files_; ///< one per scan stamp

private:
  ScanFormat format_;
};

} // namespace io
} // namespace pcl_penalty_icp
