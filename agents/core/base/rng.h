// A small, fast, allocation-free random generator (xoshiro256++ seeded through splitmix64).
// Every stochastic model in datri draws from one of these, so a world is reproducible from its
// seed and the vectorized simulator can hold thousands of generators in structure-of-arrays
// buffers (32 bytes each, against 2.5 kB for std::mt19937_64).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace datri {

class Rng {
 public:
  using result_type = std::uint64_t;

  Rng() : Rng(0) {}
  explicit Rng(std::uint64_t seed) { Seed(seed); }

  void Seed(std::uint64_t seed) {
    std::uint64_t z = seed;
    for (auto& s : s_) s = SplitMix64(z);
    has_spare_normal_ = false;
  }

  // Derives an independent generator for a sub-stream (e.g. world w, link l).
  static Rng Derive(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t z = seed ^ (0x9E3779B97F4A7C15ull * (stream + 1));
    return Rng(SplitMix64(z));
  }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  result_type operator()() {
    const std::uint64_t result = Rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  // Uniform in [0, 1), 53 bits.
  double Uniform() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform in (0, 1]: safe under log().
  double UniformOpenZero() { return 1.0 - Uniform(); }

  bool Bernoulli(double p) { return Uniform() < p; }

  // Standard normal by the Box-Muller transform, caching the second variate.
  double Normal() {
    if (has_spare_normal_) {
      has_spare_normal_ = false;
      return spare_normal_;
    }
    const double r = std::sqrt(-2.0 * std::log(UniformOpenZero()));
    const double theta = 2.0 * std::numbers::pi * Uniform();
    spare_normal_ = r * std::sin(theta);
    has_spare_normal_ = true;
    return r * std::cos(theta);
  }
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  double Exponential(double mean) { return -mean * std::log(UniformOpenZero()); }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t SplitMix64(std::uint64_t& z) {
    std::uint64_t x = (z += 0x9E3779B97F4A7C15ull);
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  }

  std::uint64_t s_[4];
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace datri
