#include "channel/core/config.h"

#include <string>

#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_util.h"

namespace datri::channel {

ChannelProfile DefaultInterAgentProfile() {
  ChannelProfile p;
  p.interval.model = IntervalKind::kUniform;
  p.interval.min_s = 0.033;
  p.interval.max_s = 0.100;
  p.latency.model = LatencyKind::kLognormal;
  p.latency.mean_s = 0.100;
  p.latency.std_s = 0.030;
  p.loss.model = LossKind::kBernoulli;
  p.loss.drop_prob = 0.1;
  return p;
}

ChannelProfile DefaultEgoProfile() {
  ChannelProfile p;
  p.interval.model = IntervalKind::kFixed;
  p.interval.value_s = 0.0333;
  p.latency.model = LatencyKind::kFixed;
  p.latency.value_s = 0.010;
  p.loss.model = LossKind::kBernoulli;
  p.loss.drop_prob = 0.0;
  return p;
}

namespace {

void CheckDelay(const std::string& field, double v) { CheckRange(field, v, 0.0, kMaxDelayS); }
void CheckPositiveDelay(const std::string& field, double v) { CheckAbove(field, v, 0.0, kMaxDelayS); }

}  // namespace

void Validate(const IntervalModel& m, std::string_view path) {
  CheckDelay(JoinPath(path, "min_interval_s"), m.min_interval_s);
  switch (m.model) {
    case IntervalKind::kFixed:
      CheckDelay(JoinPath(path, "value_s"), m.value_s);
      break;
    case IntervalKind::kUniform:
      CheckDelay(JoinPath(path, "min_s"), m.min_s);
      CheckDelay(JoinPath(path, "max_s"), m.max_s);
      CheckOrdered(JoinPath(path, "min_s"), m.min_s, m.max_s);
      break;
    case IntervalKind::kExponential:
      CheckPositiveDelay(JoinPath(path, "mean_s"), m.mean_s);
      break;
    default:
      throw ConfigError(JoinPath(path, "model"), "unknown interval model");
  }
}

void Validate(const LatencyModel& m, std::string_view path) {
  switch (m.model) {
    case LatencyKind::kFixed:
      CheckDelay(JoinPath(path, "value_s"), m.value_s);
      break;
    case LatencyKind::kUniform:
      CheckDelay(JoinPath(path, "min_s"), m.min_s);
      CheckDelay(JoinPath(path, "max_s"), m.max_s);
      CheckOrdered(JoinPath(path, "min_s"), m.min_s, m.max_s);
      break;
    case LatencyKind::kTruncatedNormal: {
      CheckDelay(JoinPath(path, "mean_s"), m.mean_s);
      CheckPositiveDelay(JoinPath(path, "std_s"), m.std_s);
      CheckDelay(JoinPath(path, "min_s"), m.min_s);
      CheckDelay(JoinPath(path, "max_s"), m.max_s);
      CheckOrdered(JoinPath(path, "min_s"), m.min_s, m.max_s);
      // The window must hold some probability, otherwise the law is numerically meaningless.
      const double a = (m.min_s - m.mean_s) / m.std_s;
      const double b = (m.max_s - m.mean_s) / m.std_s;
      if (a > 30.0 || b < -30.0 || m.max_s == m.min_s)
        throw ConfigError(JoinPath(path, "min_s"),
                          "truncation window [min_s, max_s] holds no probability of the normal");
      break;
    }
    case LatencyKind::kLognormal:
      CheckPositiveDelay(JoinPath(path, "mean_s"), m.mean_s);
      CheckPositiveDelay(JoinPath(path, "std_s"), m.std_s);
      break;
    case LatencyKind::kShiftedExponential:
      CheckDelay(JoinPath(path, "shift_s"), m.shift_s);
      CheckPositiveDelay(JoinPath(path, "mean_s"), m.mean_s);
      break;
    default:
      throw ConfigError(JoinPath(path, "model"), "unknown latency model");
  }
}

void Validate(const LossModel& m, std::string_view path) {
  switch (m.model) {
    case LossKind::kBernoulli:
      CheckProbability(JoinPath(path, "drop_prob"), m.drop_prob);
      break;
    case LossKind::kGilbertElliott:
      CheckProbability(JoinPath(path, "p_good_to_bad"), m.p_good_to_bad);
      CheckProbability(JoinPath(path, "p_bad_to_good"), m.p_bad_to_good);
      CheckProbability(JoinPath(path, "loss_prob_good"), m.loss_prob_good);
      CheckProbability(JoinPath(path, "loss_prob_bad"), m.loss_prob_bad);
      if (m.p_good_to_bad + m.p_bad_to_good <= 0.0)
        throw ConfigError(JoinPath(path, "p_bad_to_good"),
                          "p_good_to_bad + p_bad_to_good must be > 0 (chain has no stationary law)");
      break;
    default:
      throw ConfigError(JoinPath(path, "model"), "unknown loss model");
  }
}

void Validate(const ChannelProfile& p, std::string_view path) {
  Validate(p.interval, JoinPath(path, "interval"));
  Validate(p.latency, JoinPath(path, "latency"));
  Validate(p.loss, JoinPath(path, "loss"));
  CheckDelay(JoinPath(path, "no_data_aoi_s"), p.no_data_aoi_s);
}

void Validate(const ChannelConfig& c, std::string_view path) {
  Validate(c.ego, JoinPath(path, "ego"));
  Validate(c.inter_agent, JoinPath(path, "inter_agent"));
}

namespace {

std::string ReadModelName(const YAML::Node& node, std::string_view path) {
  std::string name;
  ReadField(node, "model", path, name);
  return name;
}

[[noreturn]] void UnknownModel(std::string_view path, const std::string& name,
                               const char* valid) {
  throw ConfigError(JoinPath(path, "model"),
                    "unknown model '" + name + "' (valid: " + valid + ")");
}

}  // namespace

IntervalModel LoadIntervalModel(const YAML::Node& node, std::string_view path,
                                const IntervalModel& defaults) {
  IntervalModel m = defaults;
  if (!node) return m;
  if (!node.IsMap()) throw ConfigError(path.empty() ? "<root>" : path, "expected a mapping");
  const std::string name = ReadModelName(node, path);
  if (name == "fixed") m.model = IntervalKind::kFixed;
  else if (name == "uniform") m.model = IntervalKind::kUniform;
  else if (name == "exponential") m.model = IntervalKind::kExponential;
  else if (!name.empty()) UnknownModel(path, name, "fixed, uniform, exponential");
  switch (m.model) {
    case IntervalKind::kFixed:
      RejectUnknownKeys(node, path, {"model", "value_s", "min_interval_s"});
      break;
    case IntervalKind::kUniform:
      RejectUnknownKeys(node, path, {"model", "min_s", "max_s", "min_interval_s"});
      break;
    case IntervalKind::kExponential:
      RejectUnknownKeys(node, path, {"model", "mean_s", "min_interval_s"});
      break;
  }
  ReadField(node, "value_s", path, m.value_s);
  ReadField(node, "min_s", path, m.min_s);
  ReadField(node, "max_s", path, m.max_s);
  ReadField(node, "mean_s", path, m.mean_s);
  ReadField(node, "min_interval_s", path, m.min_interval_s);
  Validate(m, path);
  return m;
}

LatencyModel LoadLatencyModel(const YAML::Node& node, std::string_view path,
                              const LatencyModel& defaults) {
  LatencyModel m = defaults;
  if (!node) return m;
  if (!node.IsMap()) throw ConfigError(path.empty() ? "<root>" : path, "expected a mapping");
  const std::string name = ReadModelName(node, path);
  if (name == "fixed") m.model = LatencyKind::kFixed;
  else if (name == "uniform") m.model = LatencyKind::kUniform;
  else if (name == "truncated_normal") m.model = LatencyKind::kTruncatedNormal;
  else if (name == "lognormal") m.model = LatencyKind::kLognormal;
  else if (name == "shifted_exponential") m.model = LatencyKind::kShiftedExponential;
  else if (!name.empty())
    UnknownModel(path, name, "fixed, uniform, truncated_normal, lognormal, shifted_exponential");
  switch (m.model) {
    case LatencyKind::kFixed:
      RejectUnknownKeys(node, path, {"model", "value_s"});
      break;
    case LatencyKind::kUniform:
      RejectUnknownKeys(node, path, {"model", "min_s", "max_s"});
      break;
    case LatencyKind::kTruncatedNormal:
      RejectUnknownKeys(node, path, {"model", "mean_s", "std_s", "min_s", "max_s"});
      break;
    case LatencyKind::kLognormal:
      RejectUnknownKeys(node, path, {"model", "mean_s", "std_s"});
      break;
    case LatencyKind::kShiftedExponential:
      RejectUnknownKeys(node, path, {"model", "shift_s", "mean_s"});
      break;
  }
  ReadField(node, "value_s", path, m.value_s);
  ReadField(node, "min_s", path, m.min_s);
  ReadField(node, "max_s", path, m.max_s);
  ReadField(node, "mean_s", path, m.mean_s);
  ReadField(node, "std_s", path, m.std_s);
  ReadField(node, "shift_s", path, m.shift_s);
  Validate(m, path);
  return m;
}

LossModel LoadLossModel(const YAML::Node& node, std::string_view path, const LossModel& defaults) {
  LossModel m = defaults;
  if (!node) return m;
  if (!node.IsMap()) throw ConfigError(path.empty() ? "<root>" : path, "expected a mapping");
  const std::string name = ReadModelName(node, path);
  if (name == "bernoulli") m.model = LossKind::kBernoulli;
  else if (name == "gilbert_elliott") m.model = LossKind::kGilbertElliott;
  else if (!name.empty()) UnknownModel(path, name, "bernoulli, gilbert_elliott");
  switch (m.model) {
    case LossKind::kBernoulli:
      RejectUnknownKeys(node, path, {"model", "drop_prob"});
      break;
    case LossKind::kGilbertElliott:
      RejectUnknownKeys(node, path, {"model", "p_good_to_bad", "p_bad_to_good", "loss_prob_good",
                                     "loss_prob_bad"});
      break;
  }
  ReadField(node, "drop_prob", path, m.drop_prob);
  ReadField(node, "p_good_to_bad", path, m.p_good_to_bad);
  ReadField(node, "p_bad_to_good", path, m.p_bad_to_good);
  ReadField(node, "loss_prob_good", path, m.loss_prob_good);
  ReadField(node, "loss_prob_bad", path, m.loss_prob_bad);
  Validate(m, path);
  return m;
}

ChannelProfile LoadChannelProfile(const YAML::Node& node, std::string_view path,
                                  const ChannelProfile& defaults) {
  ChannelProfile p = defaults;
  if (!node) return p;
  RejectUnknownKeys(node, path, {"interval", "latency", "loss", "no_data_aoi_s"});
  p.interval = LoadIntervalModel(node["interval"], JoinPath(path, "interval"), defaults.interval);
  p.latency = LoadLatencyModel(node["latency"], JoinPath(path, "latency"), defaults.latency);
  p.loss = LoadLossModel(node["loss"], JoinPath(path, "loss"), defaults.loss);
  ReadField(node, "no_data_aoi_s", path, p.no_data_aoi_s);
  Validate(p, path);
  return p;
}

ChannelConfig LoadChannelConfig(const YAML::Node& node, std::string_view path,
                                const ChannelConfig& defaults) {
  ChannelConfig c = defaults;
  if (!node) return c;
  RejectUnknownKeys(node, path, {"ego", "inter_agent"});
  c.ego = LoadChannelProfile(node["ego"], JoinPath(path, "ego"), defaults.ego);
  c.inter_agent =
      LoadChannelProfile(node["inter_agent"], JoinPath(path, "inter_agent"), defaults.inter_agent);
  Validate(c, path);
  return c;
}

}  // namespace datri::channel
