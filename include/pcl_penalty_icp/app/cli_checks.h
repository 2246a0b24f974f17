/**
 * \file cli_checks.h
 * \brief CLI11 validators for the programs' numeric flags, so that every flag is
 *        parsed, checked and refused with a message naming it (CLI11 prefixes the
 *        flag). CLI11's own number validators let NaN and infinity through, and
 *        its unsigned conversion wraps "-1" to 2^64 - 1 and saturates overflow, so
 *        reals and counts are checked on the text here. Header only (CLI11 is).
 */
#pragma once

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace pcl_penalty_icp {
namespace app {

namespace detail {

inline bool
parseReal(const std::string& text, double& value)
{
  if (text.empty())
    return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE;
}

} // namespace detail

/** \brief A finite real in [lo, hi] (use the infinities for an open side); `strict_lo`
 * excludes lo itself. */
inline CLI::Validator
finiteReal(double lo = -HUGE_VAL, double hi = HUGE_VAL, bool strict_lo = false)
{
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0.0;
        if (!detail::parseReal(text, v) || !std::isfinite(v))
          return "'" + text + "' is not a finite number";
        if (v < lo || v > hi || (strict_lo && v == lo)) {
          std::string rule = strict_lo ? "> " + CLI::detail::to_string(lo)
                                       : ">= " + CLI::detail::to_string(lo);
          if (std::isinf(lo))
            rule.clear();
          if (std::isfinite(hi))
            rule += (rule.empty() ? "<= " : " and <= ") + CLI::detail::to_string(hi);
          return "'" + text + "' must be " + rule;
        }
        return std::string();
      },
      "FINITE");
}

/** \brief A finite real > 0. */
inline CLI::Validator
positiveReal(double hi = HUGE_VAL)
{
  return finiteReal(0.0, hi, true);
}

/** \brief A whole number in [lo, hi], written in decimal digits (no sign, no
 * exponent: "-1" and "1e3" are refused instead of wrapped or truncated). */
inline CLI::Validator
count(std::uint64_t lo, std::uint64_t hi)
{
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const bool digits
            = !text.empty()
              && text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        const unsigned long long v
            = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
        if (!digits || errno == ERANGE || v < lo || v > hi)
          return "'" + text + "' must be a whole number in [" + std::to_string(lo)
                 + ", " + std::to_string(hi) + "]";
        return std::string();
      },
      "COUNT");
}

} // namespace app
} // namespace pcl_penalty_icp
