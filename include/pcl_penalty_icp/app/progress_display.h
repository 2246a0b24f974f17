/**
 * \file progress_display.h
 * \brief The mapping progress on a terminal or a log: what `penalty_mapper` shows
 *        while runMapper works.
 */
#pragma once

#include <pcl_penalty_icp/mapper/run_mapper.h>

#include <ostream>

namespace pcl_penalty_icp {
namespace app {

/** \brief Shows mapper::RunProgress on `os`: on a terminal a bar redrawn in place with
 * scans/s and ETA, otherwise a plain line about every 10% of the scans (a log file
 * keeps ten lines, not one per scan). Pass it as RunOptions::on_progress. */
class ProgressDisplay
{
public:
  ProgressDisplay(std::ostream& os, bool terminal);

  void operator()(const mapper::RunProgress& progress);

private:
  std::ostream& os_;
  bool terminal_;
};

} // namespace app
} // namespace pcl_penalty_icp
