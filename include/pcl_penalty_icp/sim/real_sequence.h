/**
 * \file real_sequence.h
 * \brief Real scans with their ground-truth trajectory, read for the stream
 *        generator (trajectory_streams.h): the scan files, their stamps and
 *        T_map_scan, in a map frame that follows io/frame.h (z up).
 *
 * Scans: a folder of KITTI `.bin` or `.pcd` files (numeric names sorted as numbers,
 * others by name; stamps from `timestamps.txt` in the folder or its parent, as for
 * io::ScanFolderDataset), or a keyframes folder with `clouds/N.pcd` and `poses/N.txt`
 * (the nuScenes layout; no stamps). Without stamps, scan i is stamped i * period and
 * the period must be given.
 *
 * Ground truth, T_world_body per pose, with T_body_scan the calibration (identity when
 * none is given):
 *  - a folder of `N.txt` files (3x4 row-major, one per scan; the default for the
 *    keyframes layout) or a KITTI pose file (one row per scan): the count must equal
 *    the scan count; the map frame is the first scan's frame (KITTI's camera world has
 *    y down);
 *  - a TUM file: stamped, it must cover the scans' stamps (poses interpolated at
 *    them); its world is taken as z up, the map frame is that world moved to the
 *    first scan's position.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>
#include <pcl_penalty_icp/io/trajectory_io.h>

#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace sim {

/** \brief Where the scans and the ground truth are. */
struct RealSequenceOptions
{
  std::string scans;       ///< scan folder, or the keyframes folder (clouds/, poses/)
  std::string trajectory;  ///< TUM file, KITTI pose file or poses folder ("": poses/)
  std::string calibration; ///< optional T_body_scan: KITTI `R:`/`T:` file or 12 numbers
  bool invert_calibration = false; ///< the file holds T_scan_body instead
  double period = 0.0;             ///< s between scans without stamps (0: not given)
};

/** \brief Scans and truth, aligned one to one. */
struct RealSequence
{
  std::vector<std::string> scan_files;
  std::vector<double> stamps;                ///< one per scan, increasing
  std::vector<io::StampedPose> ground_truth; ///< T_map_scan at each scan stamp
  std::vector<io::StampedPose> trajectory;   ///< T_map_scan, all poses (>= scans)
  std::string stamp_source;                  ///< timestamps file or "period P s"
  std::string trajectory_kind;               ///< "TUM", "KITTI poses", "poses folder"
  bool keyframes_layout = false;             ///< scans were clouds/N.pcd + poses/
  /// How the scans' sweeps were timed, for the dataset's manifest: KITTI's for a
  /// folder of velodyne .bin files (io::SweepTiming::kitti()), none for PCD files,
  /// which carry a `t` field or declare nothing (the caller may say otherwise).
  io::SweepTiming sweep;
};

/** \brief Reads the scans' list and stamps and the ground truth. Throws
 * std::runtime_error naming the file or folder: no scans, stamps missing without a
 * period, a pose count different from the scan count, a trajectory that does not
 * cover the scans' stamps, malformed files. */
RealSequence openRealSequence(const RealSequenceOptions& options);

} // namespace sim
} // namespace pcl_penalty_icp
