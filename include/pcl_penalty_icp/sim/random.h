/**
 * \file random.h
 * \brief Deterministic random streams for the simulator.
 *
 * Every random draw of the simulator comes from a std::mt19937_64 seeded with an
 * explicit sub-seed derived from the user seed, a stream id and an index (e.g. the
 * scan number), so results never depend on thread scheduling or on which scans are
 * written. Uniform and normal variates are produced here (not by the standard
 * distributions, whose algorithms differ between standard libraries) so the bytes of a
 * dataset are the same on every platform.
 */
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <random>

namespace pcl_penalty_icp {
namespace sim {

/** \brief Stream ids used with subSeed(); one per independent random process. */
enum class Stream : std::uint64_t {
  Terrain = 1,
  Trees = 2,
  Buildings = 3,
  Vibration = 4,
  Lidar = 5,
  Gnss = 6,
  Imu = 7,
  Test = 99
};

/** \brief SplitMix64 finaliser: a bijective 64-bit mix. */
inline std::uint64_t
mix64(std::uint64_t x)
{
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/** \brief The seed of stream `stream`, item `index`, for user seed `seed`. */
inline std::uint64_t
subSeed(std::uint64_t seed, Stream stream, std::uint64_t index = 0)
{
  return mix64(mix64(mix64(seed) ^ static_cast<std::uint64_t>(stream)) ^ index);
}

/** \brief A std::mt19937_64 with portable uniform and normal variates. */
class Rng
{
public:
  explicit Rng(std::uint64_t seed)
  : engine_(seed)
  {}

  /** \brief Uniform in [0, 1) with 53 random bits. */
  double
  uniform()
  {
    return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);
  }

  /** \brief Uniform in [lo, hi). */
  double
  uniform(double lo, double hi)
  {
    return lo + (hi - lo) * uniform();
  }

  /** \brief Standard normal (Box-Muller, both variates used). */
  double
  normal()
  {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0)
      u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * M_PI * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  /** \brief Three independent standard normals, drawn z first, then y, then x.
   *
   * The order is fixed here because the order in which a function's arguments are
   * evaluated is unspecified in C++ (GCC goes right to left, clang left to right): a
   * `Vector3d(normal(), normal(), normal())` would give other data for the same seed
   * under another compiler. */
  Eigen::Vector3d
  normal3()
  {
    const double z = normal();
    const double y = normal();
    const double x = normal();
    return {x, y, z};
  }

  /** \brief Normal with mean `mean` and standard deviation `sigma`. */
  double
  normal(double mean, double sigma)
  {
    return mean + sigma * normal();
  }

  /** \brief True with probability p. */
  bool
  bernoulli(double p)
  {
    return uniform() < p;
  }

  /** \brief Uniform integer in [0, n) (n > 0). */
  std::uint64_t
  index(std::uint64_t n)
  {
    return static_cast<std::uint64_t>(uniform() * static_cast<double>(n)) % n;
  }

  std::mt19937_64&
  engine()
  {
    return engine_;
  }

private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

} // namespace sim
} // namespace pcl_penalty_icp
