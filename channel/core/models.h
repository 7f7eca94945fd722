// Random draws of the three delay stages, and analytic properties of the latency laws.
// The Sample* functions and LossProcess are hot-path code: no allocation, no throw, no logging.
// They assume a validated model (see config.h).
#pragma once

#include "agents/core/base/rng.h"
#include "channel/core/config.h"

namespace datri::channel {

// Stage 1: time (s) until the next scheduled transmission, max(min_interval_s, draw) multiplied
// by delay_scale in [0, 1].
double SampleInterval(const IntervalModel& m, double delay_scale, Rng& rng);

// Stage 2: transport delay (s) of one packet, the drawn latency multiplied by delay_scale.
double SampleLatency(const LatencyModel& m, double delay_scale, Rng& rng);

// Stage 3: per-packet loss, with the state of the Gilbert-Elliott chain (unused for Bernoulli).
class LossProcess {
 public:
  // Draws the initial Gilbert-Elliott state from the chain's stationary law.
  void Reset(const LossModel& m, Rng& rng);
  // Decides whether the next transmitted packet is lost; loss probabilities are multiplied by
  // drop_scale in [0, 1]. For Gilbert-Elliott the decision uses the current state, then the
  // state moves one step.
  bool Lose(const LossModel& m, double drop_scale, Rng& rng);
  bool bad() const { return bad_; }

 private:
  bool bad_ = false;
};

// Mean of the latency law at delay_scale 1 (s). Truncated normal: the mean of the truncated law.
double MeanLatency(const LatencyModel& m);
// P(latency <= t) at delay_scale 1.
double LatencyCdf(const LatencyModel& m, double t);

// Standard normal CDF and its inverse (p in (0, 1); full double precision after refinement).
double NormalCdf(double z);
double NormalQuantile(double p);

}  // namespace datri::channel
