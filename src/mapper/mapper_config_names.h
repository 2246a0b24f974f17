// The names of MapperConfig's values shared by mapper_config.cpp (which defines them)
// and mapper_config_yaml.cpp (private to the mapper library).
#pragma once

#include <pcl_penalty_icp/cost_mode.h>

#include <string>

namespace pcl_penalty_icp {
namespace mapper {
namespace detail {

/** \brief `s` in lower case (ASCII). */
std::string lower(std::string s);

/** \brief "point-to-plane", "point-to-gaussian", "gaussian-to-gaussian" (or with
 * underscores, case-insensitive); throws std::invalid_argument otherwise. */
CostMode parseCostMode(const std::string& name);

/** \brief The name parseCostMode reads back. */
std::string costModeName(CostMode mode);

} // namespace detail
} // namespace mapper
} // namespace pcl_penalty_icp
