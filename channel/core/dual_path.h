// Dual-path delay (paper, "Dual-Path Delay Architecture"): one delay realisation carries a clean
// copy of each record (reward path, privileged) and a noisy copy (observation path). Both copies
// travel in the same packet, so they share transmission times, latency, loss decision, hold
// updates and AoI exactly.
//
// At transmission the noisy copy is made by a noise functor
//   void NoiseFn::operator()(const Record& clean, Record& noisy, double s_noise, Rng& rng) const
// which must write every field of `noisy` (no allocation, no throw). GaussianFieldNoise is the
// standard one: noisy = clean + s_noise * N(0, sigma_i^2) per field, over the flat view of a
// record made only of doubles. s_noise in [0, 1] is the curriculum noise factor; it can change at
// any time and applies to packets transmitted after the call.
//
// The noise draws come from their own generator (derived from the stream seed), so the delay
// realisation of a DualPathStream with seed s is the one of a DelayStream with seed s, whatever
// the noise.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "agents/core/base/assert.h"
#include "agents/core/base/rng.h"
#include "channel/core/delay_stream.h"

namespace datri::channel {

template <typename Record>
struct CleanNoisy {
  Record clean{};
  Record noisy{};
};

// Number of doubles in a record that is a flat sequence of doubles (a struct of doubles or a
// std::array<double, N>); records with other members or padding are rejected at compile time.
template <typename Record>
inline constexpr std::size_t kFlatSize = sizeof(Record) / sizeof(double);

template <typename Record>
struct GaussianFieldNoise {
  static_assert(std::is_trivially_copyable_v<Record>, "records must be trivially copyable");
  static_assert(sizeof(Record) % sizeof(double) == 0 && alignof(Record) == alignof(double),
                "GaussianFieldNoise needs a record made only of doubles");
  static constexpr std::size_t kN = kFlatSize<Record>;

  // 1-sigma noise per field, in the field's own unit, in the record's memory order; >= 0.
  std::array<double, kN> sigma{};

  void operator()(const Record& clean, Record& noisy, double s_noise, Rng& rng) const {
    std::array<double, kN> v;
    std::memcpy(v.data(), &clean, sizeof(Record));
    for (std::size_t i = 0; i < kN; ++i) {
      const double z = rng.Normal();  // drawn even when sigma is 0: the stream stays aligned
      v[i] += s_noise * sigma[i] * z;
    }
    std::memcpy(&noisy, v.data(), sizeof(Record));
  }
};

template <typename Record, typename NoiseFn = GaussianFieldNoise<Record>,
          std::size_t Capacity = 64>
class DualPathStream {
 public:
  using Stream = DelayStream<CleanNoisy<Record>, Capacity>;

  // Validates the profile (throws datri::ConfigError), resets with `seed`.
  DualPathStream(const ChannelProfile& profile, NoiseFn noise, std::uint64_t seed)
      : stream_(profile, seed), noise_(noise), noise_rng_(Rng::Derive(seed, kNoiseStream)) {}

  void Reset(std::uint64_t seed) {
    stream_.Reset(seed);
    noise_rng_ = Rng::Derive(seed, kNoiseStream);
  }

  void SetNoiseScale(double s_noise) {
    DATRI_ASSERT(s_noise >= 0.0 && s_noise <= 1.0, "s_noise must be in [0, 1]");
    s_noise_ = s_noise;
  }
  double noise_scale() const { return s_noise_; }
  void SetDelayScale(double s) { stream_.SetDelayScale(s); }
  void SetDropScale(double s) { stream_.SetDropScale(s); }
  NoiseFn& noise() { return noise_; }

  OfferOutcome Offer(double now, const Record& clean) { return Offer(now, clean, now); }
  OfferOutcome Offer(double now, const Record& clean, double gen_time) {
    return stream_.OfferWith(now, gen_time, [&](CleanNoisy<Record>& out) {
      out.clean = clean;
      noise_(clean, out.noisy, s_noise_, noise_rng_);
    });
  }
  int Advance(double now) { return stream_.Advance(now); }

  bool has_data() const { return stream_.has_data(); }
  const Record& clean() const { return stream_.held().clean; }  // reward path (privileged)
  const Record& noisy() const { return stream_.held().noisy; }  // observation path
  double held_gen_time() const { return stream_.held_gen_time(); }
  double Aoi(double now) const { return stream_.Aoi(now); }
  const StreamCounters& counters() const { return stream_.counters(); }
  const Stream& stream() const { return stream_; }

 private:
  static constexpr std::uint64_t kNoiseStream = 0x6e6f697365ull;  // "noise"
  Stream stream_;
  NoiseFn noise_;
  Rng noise_rng_;
  double s_noise_ = 1.0;
};

}  // namespace datri::channel
