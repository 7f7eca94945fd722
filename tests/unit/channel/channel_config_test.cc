// Configuration: project defaults, validation messages naming the field, YAML loading with
// unknown keys and unknown model names rejected.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "agents/core/base/config_error.h"
#include "channel/core/config.h"
#include "channel/core/delay_stream.h"

namespace datri::channel {
namespace {

// Returns the field named by the ConfigError that `f` throws ("" if it does not throw).
template <typename F>
std::string ErrorField(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.field();
  }
  return "";
}

TEST(ChannelConfig, DefaultsAreTheProjectNumbers) {
  const ChannelConfig c;
  EXPECT_NO_THROW(Validate(c));
  EXPECT_EQ(c.inter_agent.interval.model, IntervalKind::kUniform);
  EXPECT_DOUBLE_EQ(c.inter_agent.interval.min_s, 0.033);
  EXPECT_DOUBLE_EQ(c.inter_agent.interval.max_s, 0.100);
  EXPECT_EQ(c.inter_agent.latency.model, LatencyKind::kLognormal);
  EXPECT_DOUBLE_EQ(MeanLatency(c.inter_agent.latency), 0.100);
  EXPECT_DOUBLE_EQ(c.inter_agent.latency.std_s, 0.030);
  EXPECT_DOUBLE_EQ(c.inter_agent.loss.drop_prob, 0.1);
  EXPECT_EQ(c.ego.interval.model, IntervalKind::kFixed);
  EXPECT_DOUBLE_EQ(c.ego.interval.value_s, 0.0333);
  EXPECT_EQ(c.ego.latency.model, LatencyKind::kFixed);
  EXPECT_DOUBLE_EQ(c.ego.latency.value_s, 0.010);
  EXPECT_DOUBLE_EQ(c.ego.loss.drop_prob, 0.0);
}

TEST(ChannelConfig, ValidationNamesTheField) {
  ChannelConfig c;
  c.inter_agent.latency.std_s = 0.0;
  EXPECT_EQ(ErrorField([&] { Validate(c); }), "inter_agent.latency.std_s");
  c = ChannelConfig{};
  c.inter_agent.latency.mean_s = -0.1;
  EXPECT_EQ(ErrorField([&] { Validate(c); }), "inter_agent.latency.mean_s");
  c = ChannelConfig{};
  c.ego.latency.value_s = -0.001;  // negative delay
  EXPECT_EQ(ErrorField([&] { Validate(c); }), "ego.latency.value_s");
  c = ChannelConfig{};
  c.inter_agent.interval.min_s = 0.2;  // min > max
  EXPECT_EQ(ErrorField([&] { Validate(c); }), "inter_agent.interval.min_s");
  c = ChannelConfig{};
  c.inter_agent.loss.drop_prob = 1.2;
  EXPECT_EQ(ErrorField([&] { Validate(c); }), "inter_agent.loss.drop_prob");
  c = ChannelConfig{};
  c.inter_agent.loss.model = LossKind::kGilbertElliott;
  c.inter_agent.loss.loss_prob_bad = -0.1;
  EXPECT_EQ(ErrorField([&] { Validate(c); }), "inter_agent.loss.loss_prob_bad");
  c = ChannelConfig{};
  c.ego.interval.model = IntervalKind::kExponential;
  c.ego.interval.mean_s = 0.0;  // non-positive mean
  EXPECT_EQ(ErrorField([&] { Validate(c, "channel"); }), "channel.ego.interval.mean_s");
  c = ChannelConfig{};
  c.inter_agent.latency.model = static_cast<LatencyKind>(42);
  EXPECT_EQ(ErrorField([&] { Validate(c); }), "inter_agent.latency.model");
  // The stream constructor validates too.
  ChannelProfile p = DefaultInterAgentProfile();
  p.latency.model = LatencyKind::kShiftedExponential;
  p.latency.shift_s = -1.0;
  EXPECT_EQ(ErrorField([&] { DelayStream<double> s(p, 1); }), "latency.shift_s");
}

TEST(ChannelConfig, YamlRoundTripOfTheDefaults) {
  const YAML::Node n = YAML::Load(R"(
inter_agent:
  interval: {model: uniform, min_s: 0.033, max_s: 0.100}
  latency:  {model: lognormal, mean_s: 0.100, std_s: 0.030}
  loss:     {model: bernoulli, drop_prob: 0.1}
ego:
  interval: {model: fixed, value_s: 0.0333}
  latency:  {model: fixed, value_s: 0.010}
  loss:     {model: bernoulli, drop_prob: 0.0}
)");
  // Start from deliberately different defaults so every value must come from the YAML.
  ChannelConfig other;
  other.ego = ChannelProfile{};
  other.ego.interval.value_s = 1.0;
  other.inter_agent = ChannelProfile{};
  const ChannelConfig c = LoadChannelConfig(n, "", other);
  const ChannelConfig d;
  EXPECT_EQ(c.inter_agent.interval.model, d.inter_agent.interval.model);
  EXPECT_EQ(c.inter_agent.interval.min_s, d.inter_agent.interval.min_s);
  EXPECT_EQ(c.inter_agent.interval.max_s, d.inter_agent.interval.max_s);
  EXPECT_EQ(c.inter_agent.latency.model, d.inter_agent.latency.model);
  EXPECT_EQ(c.inter_agent.latency.mean_s, d.inter_agent.latency.mean_s);
  EXPECT_EQ(c.inter_agent.latency.std_s, d.inter_agent.latency.std_s);
  EXPECT_EQ(c.inter_agent.loss.drop_prob, d.inter_agent.loss.drop_prob);
  EXPECT_EQ(c.ego.interval.value_s, d.ego.interval.value_s);
  EXPECT_EQ(c.ego.latency.value_s, d.ego.latency.value_s);
}

TEST(ChannelConfig, YamlPartialKeepsDefaultsAndSelectsModels) {
  const YAML::Node n = YAML::Load(R"(
inter_agent:
  latency: {model: shifted_exponential, shift_s: 0.02, mean_s: 0.05}
  loss: {model: gilbert_elliott, p_good_to_bad: 0.05, p_bad_to_good: 0.3, loss_prob_bad: 0.9}
  no_data_aoi_s: 2.0
)");
  const ChannelConfig c = LoadChannelConfig(n, "channel");
  EXPECT_EQ(c.inter_agent.interval.model, IntervalKind::kUniform);  // default kept
  EXPECT_EQ(c.inter_agent.latency.model, LatencyKind::kShiftedExponential);
  EXPECT_DOUBLE_EQ(MeanLatency(c.inter_agent.latency), 0.07);
  EXPECT_EQ(c.inter_agent.loss.model, LossKind::kGilbertElliott);
  EXPECT_DOUBLE_EQ(c.inter_agent.loss.loss_prob_bad, 0.9);
  EXPECT_DOUBLE_EQ(c.inter_agent.no_data_aoi_s, 2.0);
  EXPECT_EQ(c.ego.latency.value_s, 0.010);
}

TEST(ChannelConfig, YamlRejectsUnknownKeysModelsAndBadValues) {
  auto field = [](const char* yaml) {
    return ErrorField([&] { LoadChannelConfig(YAML::Load(yaml), "channel"); });
  };
  EXPECT_EQ(field("inter_agnet: {}"), "channel.inter_agnet");
  EXPECT_EQ(field("ego: {latency: {model: fixed, value_s: 0.01, stdev_s: 0.1}}"),
            "channel.ego.latency.stdev_s");
  // A field of another model is rejected for the selected one.
  EXPECT_EQ(field("ego: {latency: {model: fixed, std_s: 0.1}}"), "channel.ego.latency.std_s");
  EXPECT_EQ(field("inter_agent: {latency: {model: gamma}}"), "channel.inter_agent.latency.model");
  EXPECT_EQ(field("inter_agent: {loss: {model: burst}}"), "channel.inter_agent.loss.model");
  EXPECT_EQ(field("inter_agent: {interval: {model: poisson}}"),
            "channel.inter_agent.interval.model");
  EXPECT_EQ(field("inter_agent: {latency: {std_s: fast}}"), "channel.inter_agent.latency.std_s");
  EXPECT_EQ(field("inter_agent: {latency: {std_s: -0.01}}"), "channel.inter_agent.latency.std_s");
  EXPECT_EQ(field("inter_agent: {loss: {drop_prob: 1.5}}"), "channel.inter_agent.loss.drop_prob");
  EXPECT_EQ(field("inter_agent: {interval: {min_s: 0.5}}"), "channel.inter_agent.interval.min_s");
  EXPECT_EQ(field("ego: {no_data_aoi_s: -1}"), "channel.ego.no_data_aoi_s");
}

}  // namespace
}  // namespace datri::channel
