// Number formatting shared by the benchmarks' tables.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace ppi_bench {

/// `v` with `prec` decimals, or "-" when it is not finite (a metric that does not
/// apply).
inline std::string
fmt(double v, int prec = 3)
{
  if (!std::isfinite(v))
    return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

} // namespace ppi_bench
