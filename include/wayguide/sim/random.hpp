#pragma once
/// @file
/// A small seeded generator whose sequence is fixed by this file alone (not by the standard
/// library's distributions, whose output differs between implementations), so that a run's
/// random disturbances and sensor noise are the same on every platform and compiler.

#include <cmath>
#include <cstdint>

namespace wayguide {

/// SplitMix64 (Steele, Lea, Flood 2014) with Box–Muller normals. Cheap, 2^64 period, and every
/// seed (0 included) gives a good stream.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next_u64() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  /// Uniform on [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  /// Standard normal (Box–Muller, both outputs used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    const double u2 = uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 6.283185307179586 * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Mixes a seed with a stream label so that independent consumers of one run seed draw
/// independent streams (wind, sensor noise, phases).
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  SeededRandom mix(seed ^ (stream * 0xD1B54A32D192ED03ULL));
  return mix.next_u64();
}

}  // namespace wayguide
