// Configuration of the three-stage delay pipeline (staleness, latency, dropout) of one stream.
//
// A stream carries records from a sender to a receiver. Its profile is
//   interval model : time between two transmissions of the sender (staleness, stage 1),
//   latency model  : transport delay of one transmitted packet (stage 2),
//   loss model     : whether a transmitted packet is lost (stage 3).
// ChannelConfig groups the two profiles of the project: the ego stream (an agent's own state,
// onboard, nearly instantaneous) and the inter-agent stream (teammate state over the network).
//
// All times are seconds. Each model struct holds the parameters of every kind it can take; only
// the fields of the selected kind are used, validated, and accepted by the YAML loader (a field of
// another kind in the YAML is rejected as unknown, so a typo cannot silently do nothing).
//
// YAML, e.g. under `channel:`
//   inter_agent:
//     interval: {model: uniform, min_s: 0.033, max_s: 0.100}
//     latency:  {model: lognormal, mean_s: 0.100, std_s: 0.030}
//     loss:     {model: bernoulli, drop_prob: 0.1}
//   ego:
//     interval: {model: fixed, value_s: 0.0333}
//     latency:  {model: fixed, value_s: 0.010}
//     loss:     {model: bernoulli, drop_prob: 0.0}
#pragma once

#include <yaml-cpp/yaml.h>

#include <string_view>

namespace datri::channel {

// Longest delay or interval any model accepts (s); longer values are treated as a typo.
inline constexpr double kMaxDelayS = 3600.0;

enum class IntervalKind {
  kFixed,        // "fixed": every value_s
  kUniform,      // "uniform": U[min_s, max_s]
  kExponential,  // "exponential": Exp(mean_s) (Poisson transmissions)
};

// Stage 1: time from one transmission to the next scheduled one. The drawn value is floored at
// min_interval_s: interval = max(min_interval_s, draw). The curriculum delay_scale multiplies the
// result (0 = the sender transmits at every offer).
struct IntervalModel {
  IntervalKind model = IntervalKind::kFixed;  // YAML `model`: fixed | uniform | exponential
  double value_s = 1.0 / 30.0;   // fixed interval (s), [0, kMaxDelayS]
  double min_s = 0.033;          // uniform lower bound (s), [0, max_s]
  double max_s = 0.100;          // uniform upper bound (s), [min_s, kMaxDelayS]
  double mean_s = 0.066;         // exponential mean (s), (0, kMaxDelayS]
  double min_interval_s = 0.0;   // floor on every interval (s), [0, kMaxDelayS]; all kinds
};

enum class LatencyKind {
  kFixed,               // "fixed": value_s
  kUniform,             // "uniform": U[min_s, max_s]
  kTruncatedNormal,     // "truncated_normal": N(mean_s, std_s^2) restricted to [min_s, max_s]
  kLognormal,           // "lognormal": lognormal whose own mean and std are mean_s, std_s
  kShiftedExponential,  // "shifted_exponential": shift_s + Exp(mean_s)
};

// Stage 2: transport delay of one packet, drawn independently per transmitted packet. The
// curriculum delay_scale multiplies the drawn value.
//  - truncated_normal: mean_s/std_s are those of the parent normal before truncation (the mean of
//    the truncated law differs when the window cuts mass; see MeanLatency()).
//  - lognormal: mean_s/std_s are the mean and standard deviation of the delay itself; the
//    underlying normal has sigma^2 = ln(1 + std^2/mean^2), mu = ln(mean) - sigma^2/2.
//  - shifted_exponential: mean_s is the mean of the exponential part; total mean = shift_s+mean_s.
struct LatencyModel {
  LatencyKind model = LatencyKind::kFixed;  // YAML `model`: see LatencyKind
  double value_s = 0.010;  // fixed latency (s), [0, kMaxDelayS]
  double min_s = 0.0;      // uniform / truncated_normal lower bound (s), [0, max_s]
  double max_s = 1.0;      // uniform / truncated_normal upper bound (s), [min_s, kMaxDelayS]
  double mean_s = 0.100;   // truncated_normal: parent mean (s), [0, kMaxDelayS];
                           // lognormal, shifted_exponential: mean (s), (0, kMaxDelayS]
  double std_s = 0.030;    // truncated_normal: parent std; lognormal: std (s), (0, kMaxDelayS]
  double shift_s = 0.0;    // shifted_exponential constant part (s), [0, kMaxDelayS]
};

enum class LossKind {
  kBernoulli,       // "bernoulli": each packet lost independently with drop_prob
  kGilbertElliott,  // "gilbert_elliott": two-state Markov chain (good/bad), bursty loss
};

// Stage 3: loss of a transmitted packet. Gilbert-Elliott: per transmitted packet, the packet is
// lost with the loss probability of the current state, then the state moves (good->bad with
// p_good_to_bad, bad->good with p_bad_to_good). The state is drawn from the stationary law at
// reset. The curriculum drop_scale multiplies the loss probabilities (drop_prob, loss_prob_good,
// loss_prob_bad); the chain itself is unchanged.
struct LossModel {
  LossKind model = LossKind::kBernoulli;  // YAML `model`: bernoulli | gilbert_elliott
  double drop_prob = 0.0;       // Bernoulli loss probability, [0, 1]
  double p_good_to_bad = 0.01;  // GE transition probability per packet, [0, 1]
  double p_bad_to_good = 0.2;   // GE transition probability per packet, [0, 1]
  double loss_prob_good = 0.0;  // GE loss probability in the good state, [0, 1]
  double loss_prob_bad = 1.0;   // GE loss probability in the bad state, [0, 1]
};

struct ChannelProfile {
  IntervalModel interval;
  LatencyModel latency;
  LossModel loss;
  // AoI reported while the receiver holds no record yet (s), [0, kMaxDelayS]; observations should
  // also use the stream's has_data flag.
  double no_data_aoi_s = 1.0;
};

// Project defaults: inter-agent = uniform [33, 100] ms interval, lognormal latency (mean 100 ms,
// std 30 ms), Bernoulli drop 0.1; ego = fixed 33.3 ms interval, fixed 10 ms latency, no drop.
ChannelProfile DefaultInterAgentProfile();
ChannelProfile DefaultEgoProfile();

struct ChannelConfig {
  ChannelProfile ego = DefaultEgoProfile();                  // an agent's own state stream
  ChannelProfile inter_agent = DefaultInterAgentProfile();  // teammate streams (j -> i)
};

// Validation: throws datri::ConfigError naming the dotted field path (path + "." + field), e.g.
// Validate(config) -> "inter_agent.latency.std_s".
void Validate(const IntervalModel& m, std::string_view path = "interval");
void Validate(const LatencyModel& m, std::string_view path = "latency");
void Validate(const LossModel& m, std::string_view path = "loss");
void Validate(const ChannelProfile& p, std::string_view path = "");
void Validate(const ChannelConfig& c, std::string_view path = "");

// YAML loading: absent fields keep their defaults; `model` selects the kind (unknown name
// rejected); keys that are not fields of the selected kind are rejected; the result is validated.
// Fields absent from the YAML (including `model`) keep the values of `defaults`.
// `path` is the dotted path of `node` used in error messages ("" at the root).
IntervalModel LoadIntervalModel(const YAML::Node& node, std::string_view path,
                                const IntervalModel& defaults = IntervalModel{});
LatencyModel LoadLatencyModel(const YAML::Node& node, std::string_view path,
                              const LatencyModel& defaults = LatencyModel{});
LossModel LoadLossModel(const YAML::Node& node, std::string_view path,
                        const LossModel& defaults = LossModel{});
ChannelProfile LoadChannelProfile(const YAML::Node& node, std::string_view path,
                                  const ChannelProfile& defaults = ChannelProfile{});
ChannelConfig LoadChannelConfig(const YAML::Node& node, std::string_view path,
                                const ChannelConfig& defaults = ChannelConfig{});

}  // namespace datri::channel
