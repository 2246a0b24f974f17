#include <pcl_penalty_icp/mapper/run_mapper.h>
#include <pcl_penalty_icp/mapper/sanity_checks.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

/** \brief Sets the heading offset from the dataset's whole streams, if they
 * hold enough forward track. */
void
headingFromStreams(const io::Dataset& dataset,
                   const MapperConfig& config,
                   Mapper& mapper,
                   std::ostream& log)
{
  if (dataset.info().imu_heading == io::HeadingReference::True) {
    mapper.setHeadingOffset(0.0, true);
    log << "heading offset: 0, not estimated (the dataset's IMU gives true heading)\n";
    return;
  }
  if (dataset.gnss().empty() || dataset.imu().empty())
    return;
  const auto delta = estimateHeadingOffset(dataset.gnss(), dataset.imu(), config.prior);
  if (delta) {
    mapper.setHeadingOffset(*delta);
    log << "heading offset from the first " << config.prior.heading_estimation_distance
        << " m of GNSS track: " << *delta * 180.0 / M_PI << " deg\n";
  } else
    log << "heading offset: not enough forward GNSS track in the streams, "
           "estimated "
           "online\n";
}

double
secondsSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

RunSummary
runMapper(const io::Dataset& dataset,
          const MapperConfig& config,
          const std::string& out_dir,
          const RunOptions& options)
{
  std::ostream& log = options.log ? *options.log : std::cerr;
  RunSummary summary;
  summary.scans_in_dataset = dataset.size();
  Mapper mapper(config, dataset.info().extrinsics);
  SanityChecks checks(dataset.info().extrinsics);
  if (options.heading_from_streams)
    headingFromStreams(dataset, config, mapper, log);
  const std::size_t every = std::max<std::size_t>(1, options.every_n);
  std::size_t total = dataset.size() > options.first
                          ? (dataset.size() - options.first + every - 1) / every
                          : 0;
  if (options.max_scans > 0)
    total = std::min(total, options.max_scans);

  RunProgress progress;
  progress.total = total;
  const auto report = [&](bool finished) {
    progress.finished = finished;
    progress.map_points = mapper.mapSize();
    progress.fallbacks = mapper.fallbacks();
    if (options.on_progress)
      options.on_progress(progress);
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t done = 0;
  for (std::size_t i = options.first; i < dataset.size() && done < total; i += every) {
    if (options.stop && options.stop->load()) {
      summary.interrupted = true;
      summary.stopped_at_index = i;
      break;
    }
    const io::Frame frame = dataset.frame(i);
    checks.observe(frame);
    mapper.process(frame);
    if (options.on_scan)
      options.on_scan(mapper);
    ++done;
    progress.done = done;
    progress.elapsed_s = secondsSince(t0);
    report(false);
  }
  report(true);
  if (summary.interrupted)
    log << "interrupted after " << done << " scans; writing what was mapped\n";
  summary.scans_processed = done;
  summary.elapsed_s = secondsSince(t0);
  summary.warnings = checks.finish(dataset.gnss(), dataset.imu(), mapper.trajectory());
  for (const std::string& w : summary.warnings)
    log << "warning: " << w << "\n";
  writeMapperOutputs(mapper, out_dir, options.write_map, summary);
  return summary;
}

} // namespace mapper
} // namespace pcl_penalty_icp
