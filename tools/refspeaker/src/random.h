// Portable random numbers for the reference speaker. The std:: distributions are not
// specified bit-for-bit and differ between standard libraries, so every distribution here
// is computed from the raw 64-bit outputs of std::mt19937_64, which is fully specified.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace lipcart::refspeaker {

// SplitMix64 finaliser: decorrelates a seed and a stream tag into an engine seed.
inline uint64_t MixSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Independent streams per purpose, so that e.g. switching noise off does not change the
// articulation drawn for the same seed.
enum class Stream : uint64_t {
  kTiming = 1,
  kTargets = 2,
  kBlinks = 3,
  kSmile = 4,
  kHead = 5,
  kNoise = 6,
  kText = 7,
};

class Rng {
 public:
  Rng(uint64_t seed, Stream stream) : engine_(MixSeed(seed, static_cast<uint64_t>(stream))) {}

  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  // Uniform integer in [0, n), unbiased (rejection of the short top range). n > 0.
  uint64_t Below(uint64_t n) {
    const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t x;
    do {
      x = engine_();
    } while (x >= limit);
    return x % n;
  }

  bool Bernoulli(double p) { return Uniform() < p; }

  // Standard normal by Box-Muller; the second value of each pair is kept for the next call.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - Uniform();  // (0, 1]: log is finite
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * 3.14159265358979323846 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }
  double Normal(double mean, double sd) { return mean + sd * Normal(); }

  // Normal clamped to [lo, hi]: bounded variability that cannot produce absurd values.
  double ClampedNormal(double mean, double sd, double lo, double hi) {
    const double v = Normal(mean, sd);
    return v < lo ? lo : (v > hi ? hi : v);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace lipcart::refspeaker
