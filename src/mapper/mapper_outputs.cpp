#include <pcl_penalty_icp/io/atomic_file.h>
#include <pcl_penalty_icp/io/cloud_io.h>
#include <pcl_penalty_icp/io/csv_table.h>
#include <pcl_penalty_icp/io/trajectory_io.h>
#include <pcl_penalty_icp/mapper/mapper_outputs.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <vector>

namespace pcl_penalty_icp {
namespace mapper {

namespace {

double
median(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double
totalMs(const ScanReport& r)
{
  return r.time_predict_ms + r.time_register_ms + r.time_update_ms;
}

} // namespace

std::string
RunSummary::text() const
{
  std::ostringstream os;
  os << std::setprecision(6);
  os << "mode                 " << mode << "\n"
     << "scans in dataset     " << scans_in_dataset << "\n"
     << "scans processed      " << scans_processed << "\n"
     << "fallbacks            " << fallbacks << "\n"
     << "skipped frames       " << skipped << "\n"
     << "map points           " << map_points << "\n"
     << "map bytes            " << map_bytes << "\n"
     << "bytes per point      " << bytes_per_point << "\n"
     << "heading offset       "
     << (heading_offset_known ? std::to_string(heading_offset_deg) + " deg" : "unknown")
     << "\n"
     << "map offset (e n u)   " << map_offset.x() << " " << map_offset.y() << " "
     << map_offset.z() << " m\n"
     << "output drift         " << output_drift;
  if (output_drift == "rigid" && alignment_fixes == 0)
    os << " (no accepted fix yet: placed by the map offset alone)";
  else if (output_drift == "rigid")
    os << " (turned " << alignment_yaw_deg << " deg about the vertical, fitted to "
       << alignment_fixes << " fixes; sd " << alignment_yaw_sigma_deg
       << " deg if their errors are independent)";
  os << "\n"
     << "elapsed              " << elapsed_s << " s\n"
     << "time per scan        median " << median_time_per_scan_ms << " ms, mean "
     << mean_time_per_scan_ms << " ms\n"
     << "interrupted          " << (interrupted ? "yes" : "no") << "\n"
     << "complete             ";
  if (interrupted)
    os << "no (interrupted at scan index " << stopped_at_index
       << ": the outputs hold the " << scans_processed << " scans mapped before it)\n";
  else
    os << "yes\n";
  os << "warnings             " << warnings.size() << "\n";
  for (const std::string& w : warnings)
    os << "warning              " << w << "\n";
  return os.str();
}

std::string
scansCsv(const Mapper& mapper)
{
  io::CsvTable table({"index",
                      "stamp",
                      "points_in_scan",
                      "points_in_cut_map",
                      "map_size",
                      "points_inserted",
                      "icp_iterations",
                      "correspondences",
                      "back_faces",
                      "residual_m",
                      "scale_per_m2",
                      "penalties",
                      "cut_map_rebuilt",
                      "time_predict_ms",
                      "time_register_ms",
                      "time_update_ms",
                      "time_total_ms",
                      "cpu_ms",
                      "fallback",
                      "skipped",
                      "translation_source",
                      "rotation_source",
                      "accel_sigma",
                      "reason"});
  for (const ScanReport& r : mapper.reports())
    table.row() << r.index << io::CsvTable::digits(r.stamp, 15) << r.points_in_scan
                << r.points_in_cut_map << r.map_size << r.points_inserted
                << r.icp_iterations << r.correspondences << r.back_faces << r.residual
                << r.scale << r.penalties << r.cut_map_rebuilt << r.time_predict_ms
                << r.time_register_ms << r.time_update_ms << totalMs(r) << r.cpu_ms
                << r.fallback << r.skipped << r.translation_source << r.rotation_source
                << r.accel_sigma << r.fallback_reason;
  return table.str();
}

void
writeMapperOutputs(const Mapper& mapper,
                   const std::string& out_dir,
                   bool write_map,
                   RunSummary& summary)
{
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  summary.out_dir = out_dir;
  summary.map_path = (fs::path(out_dir) / "map.pcd").string();
  summary.trajectory_path = (fs::path(out_dir) / "trajectory.tum").string();
  summary.scans_csv_path = (fs::path(out_dir) / "scans.csv").string();
  summary.summary_path = (fs::path(out_dir) / "summary.txt").string();
  // An empty map (e.g. stopped before the first scan) has no map.pcd: PCD cannot
  // hold zero points for pcl_viewer; summary.txt says 0 points.
  if (write_map && mapper.mapSize() > 0)
    io::savePcdBinary(summary.map_path, *mapper.mapCloud());
  else
    summary.map_path.clear();
  io::writeTum(summary.trajectory_path, mapper.trajectory());
  io::writeTextAtomically(summary.scans_csv_path, scansCsv(mapper));

  summary.mode = toString(mapper.config().mode);
  summary.fallbacks = mapper.fallbacks();
  summary.skipped = mapper.skipped();
  summary.map_points = mapper.mapSize();
  summary.map_bytes = mapper.mapMemoryBytes();
  summary.bytes_per_point
      = summary.map_points ? double(summary.map_bytes) / summary.map_points : 0.0;
  summary.heading_offset_known = mapper.headingOffsetKnown();
  summary.heading_offset_deg = mapper.headingOffset() * 180.0 / M_PI;
  summary.map_offset = mapper.mapOffset();
  summary.output_drift = toString(mapper.outputDrift());
  const MapAlignmentFit fit = mapper.outputAlignment();
  summary.alignment_yaw_deg = fit.yaw * 180.0 / M_PI;
  summary.alignment_yaw_sigma_deg = fit.yaw_sigma * 180.0 / M_PI;
  summary.alignment_fixes = fit.pairs;
  std::vector<double> t;
  double sum = 0.0;
  for (const ScanReport& r : mapper.reports()) {
    if (r.skipped)
      continue;
    t.push_back(totalMs(r));
    sum += t.back();
  }
  summary.median_time_per_scan_ms = median(t);
  summary.mean_time_per_scan_ms = t.empty() ? 0.0 : sum / t.size();
  io::writeTextAtomically(summary.summary_path, summary.text());
}

} // namespace mapper
} // namespace pcl_penalty_icp
