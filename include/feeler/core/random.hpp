// The one seeded generator used wherever feeler draws at random (simulation, test fixtures,
// benchmark data): splitmix64 with its own mappings, so a seed gives the same numbers with any
// standard library (std::*_distribution is implementation-defined).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace feeler {

class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed) : state_(seed) {}

  /// An independent stream from a seed and a tag (one per object part, per frame, ...).
  static SplitMix64 derived(std::uint64_t seed, std::uint64_t tag) {
    SplitMix64 r(seed ^ (tag * 0xD1B54A32D192ED03ull));
    r.next();
    return r;
  }

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

  /// Uniform in [0, 1): the top 53 bits as a double.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform float in [0, 1): the top 24 bits, exactly representable.
  float uniformf() { return static_cast<float>(next() >> 40) * 0x1.0p-24f; }
  /// Uniform integer in [0, n), n >= 1 (modulo bias is negligible for the small n used here).
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
  /// Uniform integer in [lo, hi], both inclusive.
  int integer(int lo, int hi) { return lo + static_cast<int>(below(static_cast<std::size_t>(hi - lo + 1))); }
  bool chance(double p) { return uniform() < p; }

  /// Standard normal (Marsaglia's polar method; the second value of each pair serves the next call).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, q;
    do {
      u = uniform(-1.0, 1.0);
      v = uniform(-1.0, 1.0);
      q = u * u + v * v;
    } while (q >= 1.0 || q == 0.0);
    const double f = std::sqrt(-2.0 * std::log(q) / q);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  std::uint64_t state_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace feeler
