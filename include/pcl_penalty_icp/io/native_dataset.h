/**
 * \file native_dataset.h
 * \brief The project's own dataset format (the simulator writes it, the mapper
 *        reads it).
 *
 * Layout of a dataset folder DIR (all text files UTF-8, '#' starts a comment line):
 *  - DIR/manifest.yaml   format name + version, dataset name, preset, seed, counts,
 *                        extrinsics (T_scan_imu as 4x4 row-major, gnss_lever_arm_scan),
 *                        optional enu_origin [lat, lon, alt], free-form `sensor` map.
 *  - DIR/scans.csv       `index,stamp,file` one row per scan (file relative to DIR).
 *  - DIR/scans/NNNNNN.pcd binary PCD, fields x y z intensity [t] (t: s from stamp).
 *  - DIR/gnss.csv        `stamp,e,n,u,c_ee,c_en,c_eu,c_nn,c_nu,c_uu,status`
 *                        (ENU metres, covariance m^2, status as io::GnssStatus int;
 *                        the reader derives GnssFix::lat_lon_alt from enu_origin).
 *  - DIR/imu.csv         `stamp,qw,qx,qy,qz,sd_roll,sd_pitch,sd_yaw`
 *                        (R_world_imu, standard deviations in rad).
 *  - DIR/groundtruth.tum optional, T_map_scan per scan in TUM format
 *                        (`stamp tx ty tz qx qy qz qw`).
 * Every file is written atomically (temporary file, then rename).
 */
#pragma once

#include <pcl_penalty_icp/io/dataset.h>
#include <pcl_penalty_icp/io/trajectory_io.h> // StampedPose

#include <map>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace io {

/** \brief Everything that goes into a native dataset, for the writer. */
struct NativeDatasetContent
{
  std::string name;
  std::string preset;
  std::uint64_t seed = 0;
  Extrinsics extrinsics;
  std::optional<Eigen::Vector3d> enu_origin_lat_lon_alt;
  std::map<std::string, std::string> sensor; ///< free-form key/value sensor notes
  std::vector<GnssFix> gnss;
  std::vector<ImuSample> imu;
  std::vector<StampedPose> ground_truth; ///< may be empty
};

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

/** \brief Reader of the native format. */
class NativeDataset : public Dataset
{
public:
  /** \brief Opens DIR; throws std::runtime_error naming the file and the problem. */
  static std::shared_ptr<NativeDataset> open(const std::string& dir);

  /** \brief True when DIR looks like a native dataset (has manifest.yaml). */
  static bool looksLike(const std::string& dir);

  const DatasetInfo& info() const override;
  Frame frame(std::size_t i) const override;
  const std::vector<GnssFix>& gnss() const override;
  const std::vector<ImuSample>& imu() const override;

  /** \brief Ground truth T_map_scan per scan (empty when the dataset has none). */
  const std::vector<StampedPose>& groundTruth() const;
  const std::string& name() const;
  /** \brief The simulator preset and seed recorded in the manifest ("" / 0 if none). */
  const std::string& preset() const;
  std::uint64_t seed() const;
  const std::map<std::string, std::string>& sensor() const;

private:
  NativeDataset() = default;
  DatasetInfo info_;
  std::string name_;
  std::string preset_;
  std::uint64_t seed_ = 0;
  std::map<std::string, std::string> sensor_;
  std::vector<double> scan_stamps_;
  std::vector<std::string> scan_files_;
  std::vector<GnssFix> gnss_;
  std::vector<ImuSample> imu_;
  std::vector<StampedPose> ground_truth_;
};

} // namespace io
} // namespace pcl_penalty_icp
