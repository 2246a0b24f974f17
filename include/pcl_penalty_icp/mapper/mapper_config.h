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
  /// The cut map's index. Incremental: the cut map's search is a voxel grid of cells
  /// twice icp.max_correspondence_distance, and the Gaussian of a registration point
  /// is computed when it is inserted; rebuild_distance and rebuild_max_scans then only
  /// set how often the scale s is re-measured. It removes the rebuild spikes (mini,
  /// one scan in 4: p99 94 instead of 226 ms per scan, same median) but on the real
  /// nuScenes keyframes its maps are 1-3% less crisp and baseline ATE is up to 8%
  /// worse (bench_real, README), so the default stays Rebuild until that is
  /// understood.
  MapIndex type = MapIndex::Rebuild;
  /// m: the cut-map kd-tree is rebuilt when the sensor moved this far since the last
  /// build (or after `rebuild_max_scans` scans); in between it is reused unchanged.
  /// The ball is gathered with radius map.r_max - rebuild_distance -
  /// fallback.max_translation (94 m). 3 m: on `lake` at one scan in 5 (5 m/s) 2 m
  /// rebuilds (kd-tree + new Gaussians) at every scan, about half the time per scan,
  /// while the mini baseline ATE is as good at 3 m (0.16 m; 0.18 m at 2 m, 0.20 m at
  /// 5 m).
  double rebuild_distance = 3.0;
  int rebuild_max_scans = 10;

  /** \brief Throws std::invalid_argument naming the first bad key (`map_index.*`). */
  void validate() const;
};

/** \brief The registration (PenaltyIterativeClosestPoint). YAML section `icp`, the
 * kernel as `robust_kernel: {type: huber, scale: 3}` inside it. */
struct IcpConfig
{
  int max_iterations = 20;
  double max_correspondence_distance = 1.0; ///< m
  double translation_epsilon = 1e-3;        ///< m: convergence on the step
  double rotation_epsilon = 5e-4;           ///< rad: convergence on the step
  /// PenaltyIterativeClosestPoint::setStopWhenObjectiveRises. Off in the mapper: the
  /// objective is summed over the matches found, so when a scan is still moving onto
  /// the map (new points come within the correspondence distance) it rises although
  /// the pose improves; on a box scan whose GNSS fix pulls it 0.2 m per iteration the
  /// rule ended ICP after 2-3 iterations, and the constant-velocity prior then ran
  /// 4 m away (test_map_anchor).
  bool stop_when_objective_rises = false;
  CostMode cost_mode = CostMode::PointToPlane; ///< eq. 7 (the paper's implementation)
  double scale = 0.0; ///< s of eq. 7 (m^-2); 0: 1 / plane variance of the cut map
  RobustKernel robust_kernel{RobustKernelType::Huber, 3.0};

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
  /// Weight of one new track heading observation in the running offset (0: the offset
  /// is never corrected after the initial estimate).
  double heading_correction_gain = 0.1;
  /// m: a GNSS fix with a horizontal sigma above this is not used for the translation
  /// increment of the prior (constant velocity instead); it still gives a penalty.
  double gnss_max_sigma = 0.5;
  /// m/s^2, 1-sigma per axis: the acceleration a constant-velocity prediction misses.
  /// Its position covariance (a dt^2 / 2)^2, with the increment's own, sets how far a
  /// GNSS translation increment may depart from the constant-velocity motion
  /// (gate.sigmas) before it is rejected. 2 m/s^2 covers a snowmobile's throttle
  /// and braking (0.16 m at 0.4 s between scans).
  double accel_sigma = 2.0;
  /// s: time constant of the receiver's position error (multipath, atmosphere and
  /// float ambiguities drift over seconds to minutes). Two fixes dt apart have
  /// independent errors for dt >> tau and nearly equal ones for dt << tau, so the
  /// increment's covariance is (1 - e^(-dt/tau)) (C1 + C2). Shorter widens the
  /// increment's gate.
  double gnss_error_correlation_s = 5.0;
  /// m of travel during which the map's position in ENU is still estimated, in the
  /// ICP modes (<= 0: the map is anchored on the first fix). The map frame
  /// is ENU shifted by an offset o (Mapper::mapOffset()); over the first
  /// `map_anchor_distance` metres o is the covariance-weighted mean of fix - antenna
  /// position (registered) over the accepted fixes, sum(C^-1)^-1 sum(C^-1 (fix -
  /// antenna)), and the trajectory and map outputs move with it rigidly; afterwards o
  /// is frozen and the fixes act only as penalties. So a first fix that is RTK float
  /// or single (sigma ~1 m, metres off) does not place the whole map: the better fixes
  /// of the first metres outweigh it (one RTK fix at once). The window must stay short
  /// compared with the distance over which ICP drifts by a GNSS sigma (the shift is
  /// rigid).
  double map_anchor_distance = 50.0;

  /** \brief Throws std::invalid_argument naming the first bad key (`prior.*`). */
  void validate() const;
};

/** \brief The GNSS outlier gate of the prior. YAML section `gate`. */
struct GateConfig
{
  /// A fix farther than this many sigmas (+1 m, +0.5 m per second since the last
  /// accepted fix) from the constant-velocity prediction is an outlier: no penalty, no
  /// increment. Sigma combines the fix's and the last accepted fix's (the prediction is
  /// only as good as the fix it last followed). In Baseline mode (no penalty: the map
  /// drifts from ENU by design) the prediction is the last accepted fix moved by the
  /// predicted motion since then.
  double sigmas = 5.0;
  /// After this many fixes in a row fail the gate the next one is accepted: by then
  /// the prediction, not the receiver, is the likelier to be wrong (a constant-velocity
  /// prediction from noisy fixes can run away faster than the gate widens).
  int max_rejections = 3;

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
  double max_translation = 3.0;          ///< m away from the prior
  double max_rotation_deg = 10.0;        ///< away from the prior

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
  const char* old_key; ///< e.g. "icp_max_iterations"
  const char* new_key; ///< e.g. "icp.max_iterations"
};

/** \brief Every member name of the former flat MapperConfig that moved into a section
 * (all but `mode` and `parallelism`), with where it lives now. */
const std::vector<MovedConfigKey>& movedMapperConfigKeys();

/** \brief Reads a YAML mapping of MapperConfig's sections (`scan:`, `map:`, ...,
 * `parallelism:`; `mode:` at the top; `icp: {robust_kernel: {type: huber, scale: 3}}`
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
