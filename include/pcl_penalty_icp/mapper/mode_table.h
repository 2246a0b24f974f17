/**
 * \file mode_table.h
 * \brief The mapper's modes as rows of one table: which measurements each uses.
 */
#pragma once

#include <pcl_penalty_icp/mapper/mapper_config.h>

namespace pcl_penalty_icp {
namespace mapper {

/** \brief What one mode uses. Every mode runs the same prior (PoseFilter + gate). */
struct ModeRow
{
  MapperMode mode;
  bool registration;     ///< ICP against the map, its result updates the filter
  bool gnss_filter;      ///< fixes update the filter (through the gate)
  bool gnss_penalty;     ///< the gated fix is an ICP penalty (eq. 4)
  bool attitude_penalty; ///< plus the two IMU attitude points (needs gnss_penalty)
  bool map_offset_state; ///< the filter estimates the map's offset b (registrations)
  /// PriorConfig::output_drift applies: registrations and fixes both move the filter,
  /// so b is the registrations' drift from the fixes
  bool drift_output;
};

/** \brief The table (one row per MapperMode, in enum order). */
inline constexpr ModeRow kModeTable[] = {
    // mode                  reg    gnss   pen    att    offset drift
    {MapperMode::Prior, false, true, false, false, false, false},
    {MapperMode::Baseline, true, false, false, false, true, false},
    {MapperMode::PenaltyGnss, true, true, true, false, true, true},
    {MapperMode::Penalty, true, true, true, true, true, true},
};

/** \brief The row of `mode`. */
constexpr const ModeRow&
modeRow(MapperMode mode)
{
  return kModeTable[static_cast<int>(mode)];
}

static_assert(modeRow(MapperMode::Prior).mode == MapperMode::Prior
                  && modeRow(MapperMode::Baseline).mode == MapperMode::Baseline
                  && modeRow(MapperMode::PenaltyGnss).mode == MapperMode::PenaltyGnss
                  && modeRow(MapperMode::Penalty).mode == MapperMode::Penalty,
              "kModeTable rows must follow the MapperMode order");

} // namespace mapper
} // namespace pcl_penalty_icp
