#include "trainer/core/config.h"

#include <cstdio>

#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_util.h"

namespace datri::trainer {
namespace {

void CheckOneOf(std::string_view field, const std::string& value,
                std::initializer_list<std::string_view> allowed) {
  std::string list;
  for (auto a : allowed) {
    if (a == value) return;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  throw ConfigError(field, "'" + value + "' is not one of {" + list + "}");
}

// Visits every field once: used by the loader and by the YAML writer, so they cannot drift.
template <typename F>
void VisitFields(TrainConfig& c, F&& f) {
  f("seed", c.seed);
  f("num_threads", c.num_threads);
  f("device", c.device);
  f("concurrent_critic", c.concurrent_critic);
  f("architecture", c.architecture);
  f("activation", c.activation);
  f("encoder_width", c.encoder_width);
  f("encoder_layers", c.encoder_layers);
  f("gru_hidden", c.gru_hidden);
  f("mlp_width", c.mlp_width);
  f("mlp_layers", c.mlp_layers);
  f("critic_width", c.critic_width);
  f("critic_layers", c.critic_layers);
  f("init_log_std", c.init_log_std);
  f("max_log_std", c.max_log_std);
  f("orthogonal_init", c.orthogonal_init);
  f("rollout_length", c.rollout_length);
  f("sequence_length", c.sequence_length);
  f("num_epochs", c.num_epochs);
  f("num_minibatches", c.num_minibatches);
  f("actor_lr", c.actor_lr);
  f("critic_lr", c.critic_lr);
  f("adam_eps", c.adam_eps);
  f("lr_decay", c.lr_decay);
  f("total_updates", c.total_updates);
  f("gamma", c.gamma);
  f("gae_lambda", c.gae_lambda);
  f("clip_ratio", c.clip_ratio);
  f("clip_value_loss", c.clip_value_loss);
  f("value_clip", c.value_clip);
  f("entropy_coef", c.entropy_coef);
  f("value_coef", c.value_coef);
  f("max_grad_norm", c.max_grad_norm);
  f("normalize_advantages", c.normalize_advantages);
  f("imitation_updates", c.imitation_updates);
  f("imitation_epochs", c.imitation_epochs);
  f("imitation_expert_mix", c.imitation_expert_mix);
  f("expert_coef", c.expert_coef);
  f("critic_warmup_updates", c.critic_warmup_updates);
  f("value_normalization", c.value_normalization);
  f("normalize_observations", c.normalize_observations);
  f("normalize_states", c.normalize_states);
  f("obs_clip", c.obs_clip);
}

}  // namespace

void Validate(const TrainConfig& c, std::string_view path) {
  auto F = [&](std::string_view name) { return JoinPath(path, name); };
  CheckRange(F("num_threads"), c.num_threads, 1, 256);
  CheckOneOf(F("device"), c.device, {"cpu", "cuda"});
  CheckOneOf(F("architecture"), c.architecture, {"gru", "mlp"});
  CheckOneOf(F("activation"), c.activation, {"tanh", "relu"});
  CheckRange(F("encoder_width"), c.encoder_width, 1, 4096);
  CheckRange(F("encoder_layers"), c.encoder_layers, 1, 8);
  CheckRange(F("gru_hidden"), c.gru_hidden, 1, 4096);
  CheckRange(F("mlp_width"), c.mlp_width, 1, 4096);
  CheckRange(F("mlp_layers"), c.mlp_layers, 1, 8);
  CheckRange(F("critic_width"), c.critic_width, 1, 4096);
  CheckRange(F("critic_layers"), c.critic_layers, 1, 8);
  CheckRange(F("init_log_std"), c.init_log_std, -5.0, 2.0);
  CheckRange(F("max_log_std"), c.max_log_std, -5.0, 5.0);
  if (c.init_log_std > c.max_log_std)
    throw ConfigError(F("init_log_std"), "value " + std::to_string(c.init_log_std) +
                                             " exceeds max_log_std " +
                                             std::to_string(c.max_log_std));
  CheckRange(F("rollout_length"), c.rollout_length, 1, 100000);
  CheckRange(F("sequence_length"), c.sequence_length, 1, c.rollout_length);
  if (c.rollout_length % c.sequence_length != 0)
    throw ConfigError(F("sequence_length"), "value " + std::to_string(c.sequence_length) +
                                                " must divide rollout_length " +
                                                std::to_string(c.rollout_length));
  CheckRange(F("num_epochs"), c.num_epochs, 1, 1000);
  CheckRange(F("num_minibatches"), c.num_minibatches, 1, 1e9);
  CheckAbove(F("actor_lr"), c.actor_lr, 0.0, 1.0);
  CheckAbove(F("critic_lr"), c.critic_lr, 0.0, 1.0);
  CheckAbove(F("adam_eps"), c.adam_eps, 0.0, 1.0);
  CheckRange(F("total_updates"), c.total_updates, 1, 1e9);
  CheckRange(F("gamma"), c.gamma, 0.0, 1.0);
  CheckRange(F("gae_lambda"), c.gae_lambda, 0.0, 1.0);
  CheckAbove(F("clip_ratio"), c.clip_ratio, 0.0, 1.0);
  CheckAbove(F("value_clip"), c.value_clip, 0.0, 100.0);
  CheckRange(F("entropy_coef"), c.entropy_coef, 0.0, 10.0);
  CheckAbove(F("value_coef"), c.value_coef, 0.0, 100.0);
  CheckAbove(F("max_grad_norm"), c.max_grad_norm, 0.0, 1e6);
  CheckAbove(F("obs_clip"), c.obs_clip, 0.0, 1e6);
  CheckRange(F("imitation_updates"), c.imitation_updates, 0, 1e9);
  CheckRange(F("imitation_epochs"), c.imitation_epochs, 1, 1000);
  CheckRange(F("imitation_expert_mix"), c.imitation_expert_mix, 0.0, 1.0);
  CheckRange(F("expert_coef"), c.expert_coef, 0.0, 1e6);
  CheckRange(F("critic_warmup_updates"), c.critic_warmup_updates, 0, 1e9);
}

TrainConfig LoadTrainConfig(const YAML::Node& node, std::string_view path) {
  TrainConfig c;
  if (!node) return c;
  if (!node.IsMap()) throw ConfigError(path.empty() ? "<root>" : path, "expected a mapping");
  std::vector<std::string> known;
  VisitFields(c, [&](std::string_view key, auto& field) {
    known.emplace_back(key);
    ReadField(node, key, path, field);
  });
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    bool found = false;
    for (const auto& k : known) found = found || k == key;
    if (!found) throw ConfigError(JoinPath(path, key), "unknown field");
  }
  return c;
}

std::string TrainConfigToYaml(const TrainConfig& config) {
  TrainConfig c = config;
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  VisitFields(c, [&](std::string_view key, auto& field) {
    out << YAML::Key << std::string(key) << YAML::Value << field;
  });
  out << YAML::EndMap;
  return out.c_str();
}

std::string TrainConfigHash(const TrainConfig& config) {
  const std::string text = TrainConfigToYaml(config);
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace datri::trainer
