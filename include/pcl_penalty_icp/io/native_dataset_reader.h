/**
 * \file native_dataset_reader.h
 * \brief Reader of the native dataset format (layout in native_format.h).
 */
#pragma once

#include <pcl_penalty_icp/io/scan_file_dataset.h>
#include <pcl_penalty_icp/io/trajectory_io.h> // StampedPose

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief Reader of the native format; scans are read lazily in frame(). */
class NativeDataset : public ScanFileDataset
{
public:
  using Ptr = pcl::shared_ptr<NativeDataset>;
  using ConstPtr = pcl::shared_ptr<const NativeDataset>;

  /** \brief Opens DIR; throws std::runtime_error naming the file and the problem. */
  static Ptr open(const std::string& dir);

  /** \brief True when DIR looks like a native dataset (has manifest.yaml). */
  static bool looksLike(const std::string& dir);

  /** \brief Ground truth T_map_scan per scan (empty when the dataset has none). */
  const std::vector<StampedPose>&
  groundTruth() const
  {
    return ground_truth_;
  }

  const std::string&
  name() const
  {
    return name_;
  }

  /** \brief The simulator preset recorded in the manifest ("" if none). */
  const std::string&
  preset() const
  {
    return preset_;
  }

  /** \brief The simulator seed recorded in the manifest (0 if none). */
  std::uint64_t
  seed() const
  {
    return seed_;
  }

  const std::map<std::string, std::string>&
  sensor() const
  {
    return sensor_;
  }

private:
  // The format stores every scan as PCD, so a file is read as PCD whatever its name.
  NativeDataset()
  : ScanFileDataset(ScanFormat::Pcd)
  {}
  std::string name_;
  std::string preset_;
  std::uint64_t seed_ = 0;
  std::map<std::string, std::string> sensor_;
  std::vector<StampedPose> ground_truth_;
};

} // namespace io
} // namespace pcl_penalty_icp
