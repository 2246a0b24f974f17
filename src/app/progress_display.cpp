#include <pcl_penalty_icp/app/progress_display.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

namespace pcl_penalty_icp {
namespace app {

namespace {

/** \brief m:ss of `s` seconds (0:00 when not finite or negative). */
std::string
clock(double s)
{
  if (!std::isfinite(s) || s < 0)
    s = 0;
  const long t = static_cast<long>(s + 0.5);
  std::ostringstream os;
  os << t / 60 << ":" << std::setw(2) << std::setfill('0') << t % 60;
  return os.str();
}

} // namespace

ProgressDisplay::ProgressDisplay(std::ostream& os, bool terminal)
: os_(os)
, terminal_(terminal)
{}

void
ProgressDisplay::operator()(const mapper::RunProgress& p)
{
  if (p.finished) {
    if (terminal_)
      os_ << "\n"; // leave the bar's line
    return;
  }
  if (p.total == 0)
    return;
  const double rate = p.elapsed_s > 0 ? p.done / p.elapsed_s : 0.0;
  const double eta = rate > 0 ? (p.total - p.done) / rate : 0.0;
  std::ostringstream line;
  line << std::fixed << std::setprecision(1);
  if (terminal_) {
    const int width = 30;
    const int filled = static_cast<int>(width * p.done / p.total);
    line << "\r[" << std::string(filled, '#') << std::string(width - filled, '.')
         << "] " << p.done << "/" << p.total << "  " << rate << " scans/s  ETA "
         << clock(eta) << "  map " << p.map_points << " pts  fallbacks " << p.fallbacks
         << "   ";
    os_ << line.str() << std::flush;
    return;
  }
  const std::size_t step = std::max<std::size_t>(1, p.total / 10);
  if (p.done % step != 0 && p.done != p.total)
    return;
  line << "scan " << p.done << "/" << p.total << "  " << rate << " scans/s  ETA "
       << clock(eta) << "  map " << p.map_points << " points  fallbacks "
       << p.fallbacks;
  os_ << line.str() << "\n" << std::flush;
}

} // namespace app
} // namespace pcl_penalty_icp
