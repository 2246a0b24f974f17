/**
 * \file sanity_checks.h
 * \brief Warnings for inputs that are legal but implausible: the run goes on (they
 *        may be right), and summary.txt counts and lists them so that a wrong map
 *        is not taken for a good one.
 */
#pragma once

#include <pcl_penalty_icp/io/frame.h>
#include <pcl_penalty_icp/io/trajectory_io.h>

#include <cstddef>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief The thresholds of SanityChecks. */
struct SanityLimits
{
  /// A scan with more non-finite points than this fraction is mostly not a scan.
  double max_nonfinite_fraction = 0.9;
  /// m: a finite point farther than this from the sensor is beyond any lidar's range
  /// (a corrupt value, not a far return).
  double max_plausible_range = 1000.0;
  /// m: the registered trajectory moving farther than this while the GNSS fixes stay
  /// within their sigmas means frozen or replayed fixes.
  double moving_distance = 10.0;
  /// Tolerance of R^T R = I and |q| = 1 for rotations.
  double rotation_tolerance = 1e-3;
};

/** \brief Collects the warnings of one run: observe() every mapped frame, then
 * finish() with the streams and the trajectory. Each warning is one line naming what
 * is implausible and where (scan indices, counts). */
class SanityChecks
{
public:
  /** \brief Checks the extrinsics' rotation at once. */
  explicit SanityChecks(const io::Extrinsics& extrinsics, SanityLimits limits = {});

  /** \brief Looks at one frame as it reaches the mapper. */
  void observe(const io::Frame& frame);

  /** \brief The warnings: those of the frames, the GNSS and IMU streams against the
   * scans' clock and the IMU stream's rotations, and GNSS fixes that do not move
   * while the registered `trajectory` does. */
  std::vector<std::string> finish(const std::vector<io::GnssFix>& gnss,
                                  const std::vector<io::ImuSample>& imu,
                                  const std::vector<io::StampedPose>& trajectory) const;

  /** \brief True when `R` is a rotation (orthonormal, det +1) within `tolerance`. */
  static bool isRotation(const Eigen::Matrix3d& R, double tolerance = 1e-3);

private:
  /// Scans of one kind of trouble: how many, the first index, the worst value.
  struct Tally
  {
    std::size_t count = 0;
    std::size_t first = 0;
    double worst = 0.0;
    void add(std::size_t index, double value);
  };

  SanityLimits limits_;
  std::vector<std::string> early_;
  Tally nonfinite_, far_, imu_rotation_;
  std::size_t frames_ = 0;
  double first_stamp_ = 0.0, last_stamp_ = 0.0;
};

} // namespace mapper
} // namespace pcl_penalty_icp
