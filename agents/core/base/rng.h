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

  // Standard normal by the ziggurat method (Marsaglia and Tsang, 2000) with 256 layers: one
  // 64-bit draw and two comparisons for ~98.8 % of the variates, no transcendental function.
  // The world draws ~20 normals per agent and step, and Box-Muller's sin/cos/log/sqrt were a
  // fifth of the simulator's time.
  double Normal() {
    const ZigguratTable& z = NormalZiggurat();
    while (true) {
      const std::uint64_t bits = (*this)();
      const int layer = static_cast<int>(bits & 0xFF);
      const double u = static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0;  // [-1, 1)
      const double x = u * z.x[layer];
      if (std::abs(x) < z.x[layer + 1]) return x;  // inside the part under the curve
      if (layer == 0) return NormalTail(u < 0.0);
      // The wedge between the curve and the layer's rectangle.
      const double y = z.f[layer] + Uniform() * (z.f[layer + 1] - z.f[layer]);
      if (y < std::exp(-0.5 * x * x)) return x;
    }
  }
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  double Exponential(double mean) { return -mean * std::log(UniformOpenZero()); }

 private:
  // Layer i is a rectangle of width x[i] between the heights f[i] = exp(-x[i]^2 / 2) and
  // f[i + 1]; all 256 layers have the area of the base layer, which holds [0, r] x [0, f(r)]
  // and the tail beyond r (x[0] is its equivalent width). x decreases from x[1] = r to x[256] = 0.
  struct ZigguratTable {
    double x[257];
    double f[257];
  };
  static constexpr double kZigguratR = 3.6541528853610088;

  static ZigguratTable BuildZigguratTable() {
    ZigguratTable z{};
    const double r = kZigguratR;
    const double fr = std::exp(-0.5 * r * r);
    const double area = r * fr + std::sqrt(0.5 * std::numbers::pi) * std::erfc(r / std::numbers::sqrt2);
    z.x[0] = area / fr;
    z.x[1] = r;
    for (int i = 1; i < 255; ++i) {
      const double height = area / z.x[i] + std::exp(-0.5 * z.x[i] * z.x[i]);
      z.x[i + 1] = std::sqrt(-2.0 * std::log(height));
    }
    z.x[256] = 0.0;
    for (int i = 0; i <= 256; ++i) z.f[i] = std::exp(-0.5 * z.x[i] * z.x[i]);
    return z;
  }
  static const ZigguratTable& NormalZiggurat() {
    static const ZigguratTable table = BuildZigguratTable();
    return table;
  }
  // The normal's tail beyond r, by Marsaglia's exponential rejection (1964).
  double NormalTail(bool negative) {
    const double r = kZigguratR;
    double a = 0.0;
    double b = 0.0;
    do {
      a = -std::log(UniformOpenZero()) / r;
      b = -std::log(UniformOpenZero());
    } while (b + b < a * a);
    return negative ? -(r + a) : r + a;
  }

  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t SplitMix64(std::uint64_t& z) {
    std::uint64_t x = (z += 0x9E3779B97F4A7C15ull);
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  }

  std::uint64_t s_[4];
};

}  // namespace datri
