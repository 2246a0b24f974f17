/**
 * \file mapper.h
 * \brief The mapper of Babin et al., "Large-scale 3D Mapping of Subarctic Forests"
 *        (FSR 2019), section 3.3: per scan predict (GNSS + IMU prior) -> register
 *        (PenaltyIterativeClosestPoint against the cut map, with penalties) -> update
 *        (epsilon insertion). Pipeline shape after KISS-ICP.
 *
 * \code
 * pcl_penalty_icp::mapper::MapperConfig config;             // paper defaults
 * config.mode = pcl_penalty_icp::mapper::MapperMode::Penalty;
 * pcl_penalty_icp::mapper::Mapper mapper(config, dataset.info().extrinsics);
 * for (std::size_t i = 0; i < dataset.size(); ++i)
 *   mapper.process(dataset.frame(i));
 * auto map = mapper.mapCloud();                              // with normals
 * \endcode
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>
#include <pcl_penalty_icp/io/trajectory_io.h>
#include <pcl_penalty_icp/mapper/cut_map.h>
#include <pcl_penalty_icp/mapper/drift_smoother.h>
#include <pcl_penalty_icp/mapper/incremental_cut_map.h>
#include <pcl_penalty_icp/mapper/local_map.h>
#include <pcl_penalty_icp/mapper/map_alignment.h>
#include <pcl_penalty_icp/mapper/map_anchor.h>
#include <pcl_penalty_icp/mapper/mapper_config.h>
#include <pcl_penalty_icp/mapper/prior.h>
#include <pcl_penalty_icp/penalty_icp.h>

#include <memory>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief What happened to one scan. */
struct ScanReport
{
  std::size_t index = 0;
  double stamp = 0.0;
  std::size_t points_in_scan = 0;    ///< after filtering, used for registration (voxel)
  std::size_t points_inserted = 0;   ///< new map points from this scan
  std::size_t points_in_cut_map = 0; ///< registration target size
  std::size_t map_size = 0;          ///< map points after the update
  int icp_iterations = 0;
  std::size_t correspondences = 0;
  std::size_t back_faces
      = 0;               ///< correspondences dropped as back faces (last iteration)
  double residual = 0.0; ///< m, RMS point-to-plane distance at the last iteration
  double scale = 0.0;    ///< s of eq. 7 used for this scan (m^-2)
  std::size_t penalties = 0;
  bool cut_map_rebuilt = false;
  double time_predict_ms = 0.0;
  double time_register_ms = 0.0; ///< includes the cut-map rebuild when there was one
  double time_update_ms = 0.0;
  /// Process CPU time of the three stages (all threads, std::clock): unlike the wall
  /// times it hardly moves when other processes load the machine.
  double cpu_ms = 0.0;
  bool fallback = false; ///< the pose is the prior's (registration failed or skipped)
  bool skipped = false;  ///< the frame was ignored (out-of-order stamp); no pose added
  /// A fallback whose scan was inserted at the prior's pose: the cut map had fewer
  /// than fallback.min_correspondences points, nothing to register against.
  bool starts_map = false;
  std::string fallback_reason;
  std::string translation_source; ///< of the prior
  /// m/s^2: the acceleration noise the prior predicted this scan with (F6).
  double accel_sigma = 0.0;
  std::string rotation_source;
  /// Motion compensation: "off", "none (...)" when it could not run, else the point
  /// times' and the motion's sources, e.g. "point-time, rotation imu, translation
  /// constant-velocity".
  std::string deskew;
};

/** \brief The mapper. Not thread-safe; one scan at a time, stamps increasing. */
class Mapper
{
public:
  /** \throws std::invalid_argument when the config is invalid. */
  Mapper(const MapperConfig& config, const io::Extrinsics& extrinsics);
  Mapper(const Mapper&) = delete;
  Mapper& operator=(const Mapper&) = delete;

  /** \brief Predict -> register -> update for one frame.
   *
   * Documented fallbacks (never an exception for bad data):
   *  - a stamp not after the previous one: the frame is skipped (report.skipped);
   *  - fewer than scan.min_scan_points after filtering (empty scan, all NaN): the pose
   * is the prior and nothing is inserted;
   *  - no GNSS fix: no penalty, constant-velocity translation; no IMU: constant
   *    velocity rotation;
   *  - ICP not converged, too few correspondences, or a result farther from the prior
   *    than fallback.max_translation / fallback.max_rotation_deg: the pose is the prior
   *    and the scan is not inserted (the map is not corrupted). A translation beyond
   *    the limit that lands within 3 sigma of the GNSS fix is accepted: that is the
   *    penalty pulling the pose back after poor fixes (the cut map was gathered around
   *    the prior, so that one scan may use points up to the pull beyond r_max).
   * In Prior mode every scan is inserted at the prior pose. */
  ScanReport process(const io::Frame& frame);

  /** \brief Poses of the scans in ENU: the map frame moved by mapOffset(), and with
   * PriorConfig::output_drift each pose by the filter's (filtered or smoothed)
   * estimate of the map's drift at that scan, or all of them by the rigid motion
   * fitted to the accepted fixes so far (rigid, outputAlignment()). A smoothed
   * trajectory is computed again (O(poses)) when a pose was added since the last call;
   * a filtered one only gains the new poses. */
  const std::vector<io::StampedPose>& trajectory() const;
  /** \brief trajectory().size(), without computing a smoothed trajectory. */
  std::size_t
  poseCount() const
  {
    return trajectory_.size();
  }
  const std::vector<ScanReport>&
  reports() const
  {
    return reports_;
  }
  /** \brief The map with normals (n1 of the local Gaussian), for pcl_viewer; in ENU
   * like trajectory(). Reading it leaves the map unchanged (see
   * LocalMap::pointsWithNormals()). */
  pcl::PointCloud<pcl::PointNormal>::Ptr mapCloud() const;
  /** \brief The last frame's scan as the mapper used it: finite, range-cropped and
   * deskewed (when deskew ran), in its scan frame; insert it at trajectory().back()
   * to stack the scans. Empty before the first frame. */
  const pcl::PointCloud<pcl::PointXYZ>&
  lastScan() const
  {
    return *last_scan_;
  }
  /** \brief The map points only, in ENU. */
  pcl::PointCloud<pcl::PointXYZ>::Ptr mapPoints() const;
  /** \brief o, p_enu = p_map + o: where the map frame (localMap(), cutMap(), the
   * registration) lies in ENU. Estimated over the first
   * PriorConfig::map_anchor_distance metres (see MapAnchor), then fixed; 0 in Prior
   * mode. */
  const Eigen::Vector3d&
  mapOffset() const
  {
    return map_offset_;
  }
  /** \brief With PriorConfig::output_drift `rigid`: the map frame's rigid motion into
   * ENU fitted to the accepted fixes so far (A1-A3), which trajectory(), mapCloud()
   * and mapPoints() apply; before any such fix, and in the other modes, the
   * translation by mapOffset(). */
  MapAlignmentFit outputAlignment() const;
  /** \brief PriorConfig::output_drift where the mode uses it (penalty-gnss,
   * penalty), `none` otherwise. */
  OutputDrift
  outputDrift() const
  {
    return output_drift_;
  }
  std::size_t
  mapSize() const
  {
    return map_->size();
  }
  /** \brief Bytes allocated by the map. */
  std::size_t
  mapMemoryBytes() const
  {
    return map_->memoryBytes();
  }
  const LocalMap&
  localMap() const
  {
    return *map_;
  }
  /** \brief The cut map used by the last registration (map frame) with
   * MapIndex::Rebuild. */
  const CutMap&
  cutMap() const
  {
    return *cut_;
  }
  /** \brief The cut map with MapIndex::Incremental (null otherwise, and in Prior
   * mode, which registers nothing). */
  const IncrementalCutMap*
  incrementalCutMap() const
  {
    return incremental_.get();
  }
  /** \brief Bytes allocated by the cut map (its own copies of the points near the
   * sensor, their search and Gaussians): bounded by r_max, not by the map. */
  std::size_t
  cutMapMemoryBytes() const
  {
    return incremental_ ? incremental_->memoryBytes() : 0;
  }

  /** \brief Magnetometer heading offset delta (rad), R_world_imu = Rz(delta) R_map_imu.
   */
  double
  headingOffset() const
  {
    return prior_.heading().offset();
  }
  bool
  headingOffsetKnown() const
  {
    return prior_.heading().known();
  }
  /** \brief Sets the offset before the first frame (e.g. from estimateHeadingOffset()
   * on the whole streams). Without it the offset is estimated online and the raw
   * magnetometer heading is used until prior.heading_estimation_distance of track was
   * seen.
   * `fixed` keeps it: no online correction (a true-heading IMU has no offset to
   * estimate). */
  void
  setHeadingOffset(double delta, bool fixed = false)
  {
    prior_.heading().setOffset(delta, fixed);
  }

  std::size_t
  fallbacks() const
  {
    return fallbacks_;
  }
  std::size_t
  skipped() const
  {
    return skipped_;
  }
  const MapperConfig&
  config() const
  {
    return config_;
  }

private:
  using Icp = PenaltyIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>;
  Penalties penaltiesFor(const PriorEstimate& prior) const;
  /** \brief Moves the map frame to offset `o` in ENU: the poses so far and the fixes
   * (of `prior` and the Prior's) follow. */
  void moveMapFrame(const Eigen::Vector3d& o, PriorEstimate& prior);
  /** \brief The frame's scan moved into its frame at the stamp (deskew.h), or the
   * scan itself when deskew is off or cannot run; report.deskew says which. */
  pcl::PointCloud<pcl::PointXYZI>::ConstPtr deskewed(const io::Frame& frame,
                                                     ScanReport& report) const;
  /** \brief Registers; returns the pose or sets report.fallback. */
  Eigen::Isometry3d registerScan(const pcl::PointCloud<pcl::PointXYZ>::Ptr& scan,
                                 const PriorEstimate& prior,
                                 ScanReport& report);

  MapperConfig config_;
  io::Extrinsics extrinsics_;
  Prior prior_;
  std::unique_ptr<LocalMap> map_;
  std::unique_ptr<CutMap> cut_;
  std::unique_ptr<IncrementalCutMap> incremental_;
  bool target_set_ = false; ///< the ICP holds the incremental cut map
  std::unique_ptr<Icp> icp_;
  MapAnchor anchor_;
  Eigen::Vector3d map_offset_ = Eigen::Vector3d::Zero();
  std::vector<io::StampedPose> trajectory_; ///< ENU by the map frame's offset only
  /// The outputs' drift correction (PriorConfig::output_drift), per pose: the filter's
  /// offset of the map frame in ENU and the map size before the scan's insertion.
  OutputDrift output_drift_ = OutputDrift::None;
  std::vector<DriftEstimate> drift_;
  std::vector<std::size_t> first_point_;
  /// `rigid`: each accepted fix with its scan's registered antenna (map frame), and
  /// how well the map frame's heading is known before any fix (rad, first scan).
  std::vector<AlignmentPair> alignment_pairs_;
  double alignment_yaw_sigma_ = 0.0;
  /// The last fit and how many pairs it had (refitted, from its turn, when new pairs
  /// came: O(pairs) a call after new fixes, a few Gauss-Newton steps).
  mutable MapAlignmentFit alignment_;
  mutable std::size_t alignment_fitted_ = 0;
  mutable std::vector<io::StampedPose> output_trajectory_; ///< trajectory() with drift
  mutable std::size_t output_poses_ = 0; ///< poses output_trajectory_ was made for
  /// Per pose, what the outputs add to a map-frame position (o, or o + b).
  std::vector<Eigen::Vector3d> outputOffsets() const;
  /// Moves map points (in id order) into ENU by their scan's output offset.
  template <typename Cloud> void toEnu(Cloud& cloud) const;
  std::vector<ScanReport> reports_;
  pcl::PointCloud<pcl::PointXYZ>::Ptr last_scan_{new pcl::PointCloud<pcl::PointXYZ>};
  bool have_stamp_ = false;
  double last_stamp_ = 0.0;
  std::size_t fallbacks_ = 0;
  std::size_t skipped_ = 0;
  /// The last registration's covariance (rotation rad^2, scan origin m^2).
  Eigen::Matrix3d C_rotation_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d C_position_ = Eigen::Matrix3d::Zero();
};

} // namespace mapper
} // namespace pcl_penalty_icp
