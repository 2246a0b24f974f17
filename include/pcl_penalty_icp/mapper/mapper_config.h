/**
 * \file mapper_config.h
 * \brief Configuration of the mapper (Babin et al., FSR 2019, section 3.3) with the
 *        paper's defaults, the four configurations compared, and a YAML loader.
 */
#pragma once

#include <pcl_penalty_icp/cost_mode.h>
#include <pcl_penalty_icp/parallelism.h>
#include <pcl_penalty_icp/penalty.h>
#include <pcl_penalty_icp/robust_kernel.h>
#include <pcl_penalty_icp/weighting.h>

#include <cstddef>
#include <string>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief The configurations of the paper plus the GNSS-only penalty. */
enum class MapperMode {
  Prior,       ///< GNSS + IMU only, no ICP
  Baseline,    ///< ICP, no penalty
  PenaltyGnss, ///< ICP + one GNSS penalty point
  Penalty      ///< ICP + GNSS + two attitude points (the paper's method)
};

/** \brief How the cut map (the registration points near the sensor) is kept. */
enum class MapIndex {
  /// IncrementalCutMap: tiles loaded and unloaded as the sensor moves, points and
  /// Gaussians added as they are inserted; nothing is ever rebuilt.
  Incremental,
  /// CutMap: the ball gathered anew with a kd-tree every rebuild_distance (the naive
  /// index, kept as the peer of bench_mapper).
  Rebuild
};

/** \brief "incremental" or "rebuild"; throws std::invalid_argument otherwise. */
MapIndex parseMapIndex(const std::string& name);
std::string toString(MapIndex index);

/** \brief Where the outputs (trajectory, map) of the modes with registrations and
 * fixes (penalty-gnss, penalty) lie in ENU. The registration always runs in the map
 * frame; only the outputs differ. */
enum class OutputDrift {
  /// The map frame moved by the map anchor's offset (Mapper::mapOffset()): the map as
  /// the registrations built it, crisp, drifting from ENU as they drift.
  None,
  /// Each scan (pose and the map points it inserted) moved by the filter's estimate of
  /// the map's drift b at that scan (p_enu = p_map + o + b): what an online user gets.
  Filtered,
  /// As Filtered with b smoothed over the whole run (drift_smoother.h, S1-S2).
  Smoothed,
  /// The whole map frame moved by one rigid motion (a turn about the vertical and a
  /// translation) fitted to every accepted fix (map_alignment.h, A1-A3): ICP's map,
  /// as crisp as `None`'s, placed by all the fixes instead of the first metres'.
  Rigid
};

/** \brief "none", "filtered", "smoothed" or "rigid"; throws std::invalid_argument
 * otherwise. */
OutputDrift parseOutputDrift(const std::string& name);
std::string toString(OutputDrift drift);

/** \brief "prior", "baseline", "penalty-gnss", "penalty" (case-insensitive); throws
 * std::invalid_argument naming the accepted names otherwise. */
MapperMode parseMapperMode(const std::string& name);
std::string toString(MapperMode mode);

/** \brief The mapper's default Parallelism (see MapperConfig::parallelism). */
inline Parallelism
mapperParallelism()
{
  Parallelism p;
  p.min_points_for_threads_gaussians = 1024;
  return p;
}

/** \brief Scan filtering (PCL filters, scan_filter.h) and motion compensation
 * (deskew.h). YAML section `scan`. */
struct ScanConfig
{
  double min_range = 1.5;   ///< m: drop returns closer (the platform itself)
  double max_range = 100.0; ///< m: drop returns farther
  double voxel_leaf = 0.5;  ///< m: voxel grid of the scan used for registration
  /// Move every scan point into the scan frame at the stamp before registration and
  /// insertion, with its time from the scan's time field or, without one, from its
  /// azimuth and the reader's sweep timing (scans with neither are taken as they are).
  bool deskew = true;
  /// The rotation inside the sweep from the IMU orientations around it (least-squares
  /// rate) where there are any; otherwise, and for the translation always, the
  /// constant velocity of the last registrations.
  bool deskew_use_imu = true;
  std::size_t min_scan_points = 50; ///< filtered scans with fewer are not registered

  /** \brief Throws std::invalid_argument naming the first bad key (`scan.*`). */
  void validate() const;
};

/** \brief The map (LocalMap): epsilon insertion, registration points and their
 * Gaussians. YAML section `map`. */
struct MapConfig
{
  double epsilon = 0.05; ///< m: a scan point is inserted only if no map point is closer
  double r_max = 100.0;  ///< m: cut map radius around the sensor (<= 0: whole map)
  double target_leaf
      = 0.3; ///< m: one registration point (Gaussian) per voxel of this size
  double tile_size = 25.0; ///< m: tiles of the registration points (cut-map gathering)
  int gaussian_k = 20;     ///< neighbours of a registration point's Gaussian
  double gaussian_radius = 1.5; ///< m: neighbours farther are ignored
  int gaussian_min_neighbours = 6;

  /// The largest gaussian_k validate() accepts: a Gaussian query block holds k
  /// neighbours per point and thread.
  static constexpr int kMaxGaussianK = 1000;

  /** \brief Throws std::invalid_argument naming the first bad key (`map.*`). */
  void validate() const;
};

/** \brief How the cut map is kept (CutMap, IncrementalCutMap). YAML section
 * `map_index`. */
struct MapIndexConfig
{
  /// The cut map's index. Incremental (default): the cut map's search is a voxel grid
  /// of cells twice icp.max_correspondence_distance, the Gaussian of a registration
  /// point is computed when it is filed, and new points are filed at the cadence
  /// below. It removes the rebuild spikes (mini, one scan in 4: p99 57 instead of
  /// 147 ms per scan, median 20.6 against 23.7 ms) with maps as good: bench_real every
  /// ATE within 4 mm; bench_paper penalty, seeds 1-4, lake ATE lower on all four
  /// (median 6.7 against 12.0 m), skidoo within 4 mm; baseline (no GNSS, chaotic: one
  /// parameter nudged moves an ATE by 2x) medians of lake's 9 seeds 12.9 against
  /// 15.0 m, either index ahead seed by seed (README). Rebuild: the naive kd-tree over
  /// the cut map, rebuilt at the cadence below.
  MapIndex type = MapIndex::Incremental;
  /// m: the cadence at which the map seen by the registration changes. Incremental:
  /// the points inserted since are filed in the search (the scale s is re-measured at
  /// the same cadence) once the sensor moved this far since the last filing, or after
  /// `rebuild_max_scans` scans, so that the scans in between register against the same
  /// map instead of each against the one before (mini baseline, 80 scans: ATE 1.39 m
  /// filing every scan, 0.43 m at this cadence). Rebuild: the cut-map kd-tree is
  /// rebuilt then, gathered with radius map.r_max - rebuild_distance -
  /// fallback.max_translation (94 m). 3 m: on `lake` at one scan in 5 (5 m/s) 2 m
  /// rebuilds (kd-tree + new Gaussians) at every scan, about half the time per scan,
  /// while the mini baseline ATE is as good at 3 m (0.16 m; 0.18 m at 2 m, 0.20 m at
  /// 5 m).
  double rebuild_distance = 3.0;
  int rebuild_max_scans = 10;

  /** \brief Throws std::invalid_argument naming the first bad key (`map_index.*`). */
  void validate() const;
};

/** \brief The mapper's default InformationWeighting: the library's, with a floor on a
 * registration's translation sigma of 1 cm, the blur of the maps ICP builds (stacked
 * scans' plane sigma 1.1-1.2 cm, on the simulated RS-16 and the real HDL-32 alike): a
 * registration against the map is not more precise than the map. */
inline InformationWeighting
mapperInformationWeighting()
{
  InformationWeighting w;
  w.registration_sigma = 0.01;
  return w;
}

/** \brief The registration (PenaltyIterativeClosestPoint). YAML section `icp`, the
 * kernel as `robust_kernel: {type: cauchy, scale: 3, adaptive_scale: true}` inside it,
 * the information weighting as `information: {range_sigma: .., correlation_length: ..,
 * registration_sigma: ..}`. */
struct IcpConfig
{
  int max_iterations = 20;
  double max_correspondence_distance = 1.0; ///< m
  /// m: converged after a step that moves the scan's points by at most this (RMS)
  /// and rotates by at most rotation_epsilon (setStepMotionEpsilon)
  double translation_epsilon = 1e-3;
  double rotation_epsilon = 5e-4; ///< rad: see translation_epsilon
  /// PenaltyIterativeClosestPoint::setStopWhenObjectiveRises. Off in the mapper: the
  /// objective is summed over the matches found, so when a scan is still moving onto
  /// the map (new points come within the correspondence distance) it rises although
  /// the pose improves; on a box scan whose GNSS fix pulls it 0.2 m per iteration the
  /// rule ended ICP after 2-3 iterations, and the constant-velocity prior then ran
  /// 4 m away (test_map_anchor).
  bool stop_when_objective_rises = false;
  /// PenaltyIterativeClosestPoint::setRejectBackFaces: a scan point that sees a map
  /// surface from behind (the far side of a trunk, a car or a wall passed, matched to
  /// its near side within the correspondence distance) is not matched. Each map
  /// point's normal faces the sensor that inserted it.
  bool reject_back_faces = true;
  CostMode cost_mode = CostMode::PointToPlane; ///< eq. 7 (the paper's implementation)
  double scale = 0.0; ///< s of eq. 7 (m^-2); 0: 1 / plane variance of the cut map
  /// Cauchy (Babin, Giguere, Pomerleau, ICRA 2019), widened while the residuals'
  /// spread exceeds their model (RobustKernel::adaptive_scale). Was Huber: a scan sees
  /// what the map does not hold yet (the far sides of trunks passed, the frontier),
  /// and each such return kept Huber's constant pull k toward the map already built,
  /// so the registrations lagged (forest, one scan a second: 2.1% of the distance
  /// against 1.0% with Cauchy, baseline). README "Robust kernel".
  RobustKernel robust_kernel{RobustKernelType::Cauchy, 3.0, true};
  /// The point term against the penalties (weighting.h). Information (default): each
  /// correspondence with its own variance, deflated for correlation, floored at the
  /// map's blur; the paper's normalised eq. 4 stays available as Paper.
  Weighting weighting = Weighting::Information;
  InformationWeighting information = mapperInformationWeighting();

  /** \brief Throws std::invalid_argument naming the first bad key (`icp.*`). */
  void validate() const;
};

/** \brief The prior (Prior, HeadingOffsetEstimator) and where the map lies in ENU
 * (MapAnchor). YAML section `prior`. */
struct PriorConfig
{
  /// m of GNSS track, moving forward, used to estimate the magnetometer heading offset.
  double heading_estimation_distance = 20.0;
  double moving_speed = 0.5;          ///< m/s: slower counts as standing still
  double heading_track_segment = 2.0; ///< m of track per heading observation
  /// rad: what one track heading observation and the IMU's x axis disagree by beyond
  /// the fixes' noise (side slip, vibration), H1 of heading_offset.h.
  double heading_observation_sigma = 0.02;
  /// rad per sqrt(m): the random walk of a magnetic heading offset along the way
  /// (local magnetic disturbances), H2; 0: a constant offset.
  double heading_offset_walk = 0.002;
  /// m/s^2, 1-sigma per axis: the acceleration a constant-velocity prediction misses
  /// (white, PoseFilter F2), at most. 2 m/s^2 covers a snowmobile's throttle and
  /// braking and a car's ordinary driving (0.16 m at 0.4 s between scans). Prior mode
  /// predicts with it; the registering modes with what their registrations show, up to
  /// it (accel_sigma_min), and their registration gate allows it.
  double accel_sigma = 2.0;
  /// m/s^2: in the registering modes the filter predicts with the acceleration noise
  /// its registrations show (AccelNoiseEstimator, F6), between this and accel_sigma:
  /// a sled at walking pace predicted with 2 m/s^2 is given +-1 m at 1 s between
  /// scans, where its registrations land within 0.3 m, and a fix 6 m off then passes
  /// the gate. Equal to accel_sigma: nothing is learnt.
  double accel_sigma_min = 0.1;
  /// m/s, 1-sigma per axis of the velocity before any measurement (a platform that may
  /// already be moving at the first scan).
  double initial_velocity_sigma = 5.0;
  /// m per sqrt(m): the random walk of the map's offset b from the GNSS frame, what the
  /// registrations drift per distance travelled (PoseFilter F2).
  double map_drift_sigma = 0.05;
  /// rad/s: the error rate of the IMU's rotation change between two scans (gyro drift,
  /// vibration), 1-sigma per axis.
  double imu_rotation_rate_sigma = 0.02;
  /// rad/s^2: the angular acceleration a constant angular velocity misses (no IMU).
  double angular_accel_sigma = 1.0;
  /// m, rad: added to a registration's covariance from its Hessian (1-sigma per axis),
  /// in the filter and its gate. The Hessian sees only independent noise; the error of
  /// a real registration against its prediction is dominated by what it does not see
  /// (residual motion distortion, the map's blur, scan-to-scan jitter of the voxel
  /// grids): on KITTI-360 at 10 Hz corrections of 7-10 cm are ordinary.
  double registration_sigma = 0.05;
  double registration_rotation_sigma = 0.005;
  /// m of travel during which the map's position in ENU is still estimated, in the
  /// ICP modes (<= 0: the map is anchored on the first fix). The map frame
  /// is ENU shifted by an offset o (Mapper::mapOffset()); over the first
  /// `map_anchor_distance` metres o is the covariance-weighted mean of fix - antenna
  /// position (predicted before the fix, then registered) over the accepted fixes,
  /// sum(C^-1)^-1 sum(C^-1 (fix - antenna)), C the fix's covariance plus the antenna
  /// position's (the prediction's or the registration's), and the outputs move
  /// with it rigidly; afterwards o is frozen and the fixes act as penalties (and on the
  /// filter's map offset b). So a first fix that is RTK float or single (sigma ~1 m,
  /// metres off) does not place the whole map: the better fixes of the first metres
  /// outweigh it (one RTK fix at once). The window must stay short compared with the
  /// distance over which ICP drifts by a GNSS sigma (the shift is rigid).
  double map_anchor_distance = 50.0;
  /// Where the outputs lie in ENU (penalty-gnss, penalty; the other modes ignore it).
  /// The default, `rigid`, moves the whole map and trajectory by one rigid motion
  /// fitted to every accepted fix (a turn about the vertical and a translation, A1-A3),
  /// so the map stays ICP's, as crisp as `none`: a heading offset error turns the whole
  /// map (forest seed 2: 0.42 deg, 7 m at 400 m; penalty ATE 5.82 -> 3.33 m,
  /// prior 4.10). `filtered` and `smoothed` move each scan by the filter's drift b:
  /// closer to the fixes, but not rigid, so the scans stack blurrier (README,
  /// "Drift-corrected outputs").
  OutputDrift output_drift = OutputDrift::Rigid;

  /** \brief Throws std::invalid_argument naming the first bad key (`prior.*`). */
  void validate() const;
};
/** \brief The one outlier test of fixes and registrations (MahalanobisGate). */
struct GateConfig
{
  /// A fix or registration whose innovation is farther than this many sigmas
  /// (Mahalanobis distance, with the filter's and the measurement's covariance) from
  /// the prediction is an outlier: a rejected fix gives no penalty and no update, a
  /// rejected registration falls back to the prior.
  double sigmas = 5.0;
  /// Fixes in a row outside the gate whose innovations agree with each other (each
  /// within `sigmas` of their mean): the prediction moved, not the receiver, and the
  /// last of them is accepted (the filter widened by the jump).
  int evidence = 3;

  /** \brief Throws std::invalid_argument naming the first bad key (`gate.*`). */
  void validate() const;
};
/** \brief The penalties of the registration. YAML section `penalties`, the attitude
 * points as `attitude:` inside it. */
struct PenaltiesConfig
{
  AttitudePenaltyConfig attitude; ///< geometry and stddev of the attitude points
  /// Multiplies the reported GNSS covariance (1: trust the receiver).
  double gnss_covariance_scale = 1.0;

  /** \brief Throws std::invalid_argument naming the first bad key (`penalties.*`). */
  void validate() const;
};

/** \brief When a registration is refused: the scan keeps the prior pose and is not
 * inserted. YAML section `fallback`. */
struct FallbackConfig
{
  std::size_t min_correspondences = 100; ///< absolute floor
  double min_correspondence_ratio = 0.2; ///< of the filtered scan points
  /// m: how far a registration is expected to move the scan from the prior at most:
  /// the margin of the cut map's ball inside r_max. (Registrations are rejected by the
  /// gate, not by this.)
  double max_translation = 3.0;

  /** \brief Throws std::invalid_argument naming the first bad key (`fallback.*`). */
  void validate() const;
};

/** \brief Every parameter of the mapper, one part per component. The defaults are
 * the paper's where it gives one (map.epsilon 5 cm, map.r_max 100 m) and otherwise
 * values that work on the simulated RS-16 forest. The YAML sections are the member
 * names and their keys the parts' member names (`map: {epsilon: 0.05}`). */
struct MapperConfig
{
  MapperMode mode = MapperMode::Penalty;
  ScanConfig scan;
  MapConfig map;
  MapIndexConfig map_index;
  IcpConfig icp;
  PriorConfig prior;
  GateConfig gate;
  PenaltiesConfig penalties;
  FallbackConfig fallback;
  /// The one parallelism setting of the mapper and its registration (YAML section
  /// `parallelism`): the ICP's stages, the Gaussians computed at insertion
  /// (min_points_for_threads_gaussians) and the epsilon test of an insertion
  /// (min_points_for_threads_search). The mapper computes a few thousand Gaussians
  /// per scan (~3 us each), so its minimum for them is 1024, not the library's 4096.
  /// Maps and poses do not depend on it.
  Parallelism parallelism = mapperParallelism();

  /** \brief The one check of every field: each part's validate() (in the order of the
   * members), then the parallelism's. Throws std::invalid_argument naming the first
   * bad field by its dotted key (e.g. `map.epsilon`), the rule and the value. Lengths
   * have bounds that keep the grids within memory (map.epsilon and scan.voxel_leaf
   * >= 1 mm, map.target_leaf >= 1 cm), counts have upper bounds (map.gaussian_k <=
   * MapConfig::kMaxGaussianK, icp.max_iterations <= 10000), and every real must be
   * finite (map.r_max and prior.map_anchor_distance keep their <= 0 meanings). */
  void validate() const;
};

/** \brief A key of the flat configuration of before the sections, and its dotted key
 * now. */
struct MovedConfigKey
{
  const char* old_key;              ///< e.g. "icp_max_iterations"
  const char* new_key;              ///< e.g. "icp.max_iterations"; "" when removed
  const char* removed_because = ""; ///< why a removed key has no successor
};

/** \brief Every member name of the former flat MapperConfig that moved into a section
 * (all but `mode` and `parallelism`), with where it lives now. */
const std::vector<MovedConfigKey>& movedMapperConfigKeys();

/** \brief Reads a YAML mapping of MapperConfig's sections (`scan:`, `map:`, ...,
 * `parallelism:`; `mode:` at the top; `icp: {robust_kernel: {type: cauchy, scale: 3}}`
 * and `penalties: {attitude: {...}}` nested), starting from the defaults, then
 * validate(). Unknown keys (at the top or inside a section, named by their dotted key
 * such as `map.foo`; also dotted spellings such as `map.epsilon:` at the top: only the
 * nested one is read), a key of the former flat layout at the top (named with its new
 * key: `key 'epsilon' moved to 'map.epsilon'`), a section that is not a mapping, keys
 * given twice, values of the wrong type, values validate() refuses, an empty file and
 * unreadable files throw std::runtime_error naming the file and the key. */
MapperConfig loadMapperConfigYaml(const std::string& path);

/** \brief The configuration as YAML text, in sections (loadMapperConfigYaml reads it
 * back). */
std::string toYaml(const MapperConfig& config);

} // namespace mapper
} // namespace pcl_penalty_icp
