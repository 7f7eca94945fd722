// The three-stage delay pipeline of one stream (sender -> receiver), paper eqs. (2)-(3):
//   1. staleness: the sender transmits at random intervals (IntervalModel),
//   2. latency:   each transmitted packet is delayed by a random transport time (LatencyModel),
//   3. dropout:   each transmitted packet may be lost (LossModel),
// and the receiver's sample-and-hold record with its Age of Information.
//
// Time is `double` seconds on a time base chosen by the caller (simulation time in the
// vectorized simulator, wall clock in the emulator); every call passes `now`, which must not
// decrease. Per step: the sender side calls Offer(now, record) with the newest record, the
// receiver side calls Advance(now), then reads held()/Aoi(now).
//
// Offer semantics. The sender keeps a transmission schedule: a transmission happens at the first
// offer with now >= next_transmission_time(); the next scheduled time is the previous scheduled
// time plus a fresh interval (so the long-run transmission rate is the configured one, not
// rounded up to the offer period); if that is still <= now (offers slower than the interval),
// the schedule restarts at now + interval. The very first offer after Reset() transmits.
// The transmitted packet gets a latency draw (arrival = now + latency) and a loss decision; a lost
// packet never arrives.
//
// Receiver semantics. Advance(now) delivers, in arrival-time order, every in-flight packet with
// arrival time <= now. A delivered packet replaces the held record unless its generation time is
// older than the held record's (an out-of-order arrival under random latency): then it is
// discarded and counted in discarded_stale. Hence held_gen_time() never decreases.
// AoI(now) = now - held_gen_time() (clamped at 0 against clock skew); with nothing held it is the
// profile's no_data_aoi_s and has_data() is false.
//
// Capacity: in-flight packets live in a fixed array of `Capacity` slots. When a packet is
// transmitted while all slots are taken, the oldest in-flight packet (earliest transmission) is
// dropped to make room and counted in dropped_overflow. Memory is about
// Capacity * (sizeof(Record) + 24) bytes per stream: choose Capacity near
// (max latency / min interval) + a margin for large pools.
//
// Curriculum: delay_scale in [0, 1] multiplies every interval and latency draw, drop_scale in
// [0, 1] every loss probability; both apply to draws made after the call, so they can change at
// any time (normally per episode). delay_scale = 0 and drop_scale = 0: every offer is
// transmitted and delivered at once (AoI 0 right after Offer(now) + Advance(now)).
//
// After construction nothing allocates, throws or logs; misuse (a scale outside [0, 1]) is a
// DATRI_ASSERT.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <limits>
#include <type_traits>

#include "agents/core/base/assert.h"
#include "agents/core/base/rng.h"
#include "channel/core/config.h"
#include "channel/core/models.h"

namespace datri::channel {

// Counters since the last Reset(). Invariant:
// transmitted = dropped_loss + dropped_overflow + delivered + discarded_stale + in_flight.
struct StreamCounters {
  std::uint64_t offered = 0;           // Offer() calls
  std::uint64_t transmitted = 0;       // offers that were transmitted (schedule due)
  std::uint64_t dropped_loss = 0;      // transmitted packets lost by the loss model
  std::uint64_t dropped_overflow = 0;  // in-flight packets evicted because all slots were taken
  std::uint64_t delivered = 0;         // arrivals that replaced the held record
  std::uint64_t discarded_stale = 0;   // arrivals older than the held record (out of order)
};

enum class OfferOutcome {
  kNotDue,    // no transmission at this offer (staleness)
  kLost,      // transmitted and lost (dropout)
  kInFlight,  // transmitted, will arrive at now + latency
};

template <typename Record, std::size_t Capacity = 64>
class DelayStream {
  static_assert(std::is_trivially_copyable_v<Record>, "records must be trivially copyable");
  static_assert(std::is_default_constructible_v<Record>, "records must be default constructible");
  static_assert(Capacity >= 1, "capacity must be at least one packet");

 public:
  static constexpr std::size_t kCapacity = Capacity;

  // Validates the profile (throws datri::ConfigError) and resets with `seed`.
  DelayStream(const ChannelProfile& profile, std::uint64_t seed) : profile_(profile) {
    Validate(profile_);
    Reset(seed);
  }

  // Empties the channel and the hold, zeroes the counters, reseeds, redraws the loss state.
  // Keeps the profile and the curriculum scales.
  void Reset(std::uint64_t seed) {
    rng_.Seed(seed);
    loss_.Reset(profile_.loss, rng_);
    next_tx_time_ = -std::numeric_limits<double>::infinity();
    n_in_flight_ = 0;
    earliest_arrival_ = std::numeric_limits<double>::infinity();
    next_seq_ = 0;
    has_data_ = false;
    held_ = Record{};
    held_gen_time_ = -std::numeric_limits<double>::infinity();
    held_arrival_time_ = -std::numeric_limits<double>::infinity();
    counters_ = StreamCounters{};
  }

  void SetDelayScale(double s) {
    DATRI_ASSERT(s >= 0.0 && s <= 1.0, "delay_scale must be in [0, 1]");
    delay_scale_ = s;
  }
  void SetDropScale(double s) {
    DATRI_ASSERT(s >= 0.0 && s <= 1.0, "drop_scale must be in [0, 1]");
    drop_scale_ = s;
  }
  double delay_scale() const { return delay_scale_; }
  double drop_scale() const { return drop_scale_; }

  // Sender side: offers the newest record, generated at `gen_time` (defaults to now).
  OfferOutcome Offer(double now, const Record& record) { return Offer(now, record, now); }
  OfferOutcome Offer(double now, const Record& record, double gen_time) {
    return OfferWith(now, gen_time, [&record](Record& out) { out = record; });
  }

  // As Offer(), but the packet's record is written by fill(Record&), called only when a packet
  // enters the channel (transmitted and not lost). Used to build records lazily, e.g. noise.
  template <typename Fill>
  OfferOutcome OfferWith(double now, double gen_time, Fill&& fill) {
    ++counters_.offered;
    if (now < next_tx_time_) return OfferOutcome::kNotDue;
    ++counters_.transmitted;
    const double interval = SampleInterval(profile_.interval, delay_scale_, rng_);
    next_tx_time_ = next_tx_time_ + interval;
    if (!(next_tx_time_ > now)) next_tx_time_ = now + interval;
    const double latency = SampleLatency(profile_.latency, delay_scale_, rng_);
    if (loss_.Lose(profile_.loss, drop_scale_, rng_)) {
      ++counters_.dropped_loss;
      return OfferOutcome::kLost;
    }
    std::size_t slot = n_in_flight_;
    if (n_in_flight_ == Capacity) {
      slot = 0;
      for (std::size_t i = 1; i < n_in_flight_; ++i)
        if (meta_[i].seq < meta_[slot].seq) slot = i;
      ++counters_.dropped_overflow;
    } else {
      ++n_in_flight_;
    }
    PacketMeta& p = meta_[slot];
    p.gen_time = gen_time;
    p.arrival_time = now + latency;
    p.seq = next_seq_++;
    fill(records_[slot]);
    UpdateEarliestArrival();
    return OfferOutcome::kInFlight;
  }

  // Receiver side: delivers every packet with arrival_time <= now, in arrival order. Returns how
  // many replaced the held record.
  int Advance(double now) {
    int replaced = 0;
    // Most calls deliver nothing: the earliest arrival, kept up to date, avoids touching slots.
    if (n_in_flight_ == 0 || now < earliest_arrival_) return 0;
    while (n_in_flight_ > 0) {
      std::size_t best = Capacity;
      for (std::size_t i = 0; i < n_in_flight_; ++i) {
        if (meta_[i].arrival_time <= now &&
            (best == Capacity || meta_[i].arrival_time < meta_[best].arrival_time ||
             (meta_[i].arrival_time == meta_[best].arrival_time &&
              meta_[i].seq < meta_[best].seq)))
          best = i;
      }
      if (best == Capacity) break;
      const PacketMeta& p = meta_[best];
      if (has_data_ && p.gen_time < held_gen_time_) {
        ++counters_.discarded_stale;
      } else {
        held_ = records_[best];
        held_gen_time_ = p.gen_time;
        held_arrival_time_ = p.arrival_time;
        has_data_ = true;
        ++counters_.delivered;
        ++replaced;
      }
      const std::size_t last = n_in_flight_ - 1;
      if (best != last) {
        meta_[best] = meta_[last];
        records_[best] = records_[last];
      }
      --n_in_flight_;
    }
    UpdateEarliestArrival();
    return replaced;
  }

  bool has_data() const { return has_data_; }
  // The held record (a default-constructed Record while !has_data()).
  const Record& held() const { return held_; }
  // Generation time of the held record (-inf while !has_data()).
  double held_gen_time() const { return held_gen_time_; }
  // Arrival time of the held record (-inf while !has_data()).
  double held_arrival_time() const { return held_arrival_time_; }
  // Age of Information at `now` (eq. 3 in continuous time).
  double Aoi(double now) const {
    if (!has_data_) return profile_.no_data_aoi_s;
    const double age = now - held_gen_time_;
    return age > 0.0 ? age : 0.0;
  }

  const StreamCounters& counters() const { return counters_; }
  std::size_t in_flight() const { return n_in_flight_; }
  double next_transmission_time() const { return next_tx_time_; }
  // When the next in-flight packet arrives (the earliest time Advance delivers); +inf when none.
  double next_arrival_time() const {
    return n_in_flight_ > 0 ? earliest_arrival_ : std::numeric_limits<double>::infinity();
  }
  const ChannelProfile& profile() const { return profile_; }

 private:
  // An in-flight packet's schedule; its record sits at the same index of records_. The scans
  // over the slots (earliest arrival, delivery order, eviction) then read 24 bytes a slot
  // instead of the cache lines of a whole record.
  struct PacketMeta {
    double gen_time = 0.0;
    double arrival_time = 0.0;
    std::uint64_t seq = 0;
  };

  void UpdateEarliestArrival() {
    double t = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n_in_flight_; ++i) t = std::min(t, meta_[i].arrival_time);
    earliest_arrival_ = t;
  }

  // Hot fields first, the held record next, the in-flight slots last: a step reads the header
  // and the held record of every stream, but rarely the slots.
  double next_tx_time_ = 0.0;
  double earliest_arrival_ = 0.0;
  std::size_t n_in_flight_ = 0;
  bool has_data_ = false;
  double held_gen_time_ = 0.0;
  double held_arrival_time_ = 0.0;
  double delay_scale_ = 1.0;
  double drop_scale_ = 1.0;
  Rng rng_;
  LossProcess loss_;
  std::uint64_t next_seq_ = 0;
  Record held_{};
  ChannelProfile profile_;
  StreamCounters counters_;
  std::array<PacketMeta, Capacity> meta_{};
  std::array<Record, Capacity> records_{};
};

}  // namespace datri::channel
