#include "trainer/node/trainer_node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "agents/core/base/build_info.h"
#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_override.h"
#include "agents/core/observation.h"
#include "agents/core/policy_file.h"
#include "agents/world/global_state.h"
#include "trainer/core/policy_writer.h"

namespace datri::trainer {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

bool AllFinite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}
// Two episodes of critic-only updates: in the smoke_training run from the shipped policy the
// first actor update otherwise had KL 0.066 and value loss 13.9 (fresh critic and return
// statistics).
constexpr int kWarmupFromTrainedPolicy = 2;

}  // namespace

TrainerNode::TrainerNode(const runtime::Scenario& scenario, const TrainerNodeOptions& options)
    : sc_(scenario), opt_(options) {
  if (opt_.batch_episodes < 1 || opt_.batch_episodes > 10000)
    throw ConfigError("--batch-episodes", "must be in [1, 10000]");
  if (opt_.max_lag < 0) throw ConfigError("--max-lag", "must be >= 0");
  n_ = sc_.env.num_agents;
  obs_dim_ = agents::ObservationDim(n_, sc_.env.observation);
  state_dim_ = world::GlobalStateDim(n_);
  if (opt_.output.empty()) opt_.output = (fs::path(sc_.system.output) / "trainer").string();

  TrainConfig cfg;
  const std::string config_path = !opt_.config.empty() ? opt_.config : sc_.TrainerConfigPath();
  if (!config_path.empty()) {
    if (!fs::exists(config_path))
      throw ConfigError(opt_.config.empty() ? "system.trainer_config" : "--trainer-config",
                        "no such file: " + config_path);
    const YAML::Node root = ReadYamlFile(config_path);
    cfg = root["trainer"] ? LoadTrainConfig(root["trainer"]) : LoadTrainConfig(root);
    spdlog::info("trainer config from {}", config_path);
  }
  const std::string init = !opt_.init.empty() ? opt_.init : (sc_.Scripted() ? "" : sc_.PolicyPath());
  agents::PolicyFile file;
  if (!init.empty()) {
    file = agents::ReadPolicyFile(init);
    if (file.obs_dim != obs_dim_)
      throw ConfigError(opt_.init.empty() ? "system.policy" : "--init-policy",
                        "policy observation size " + std::to_string(file.obs_dim) +
                            " does not match the scenario's " + std::to_string(obs_dim_));
    cfg = ConfigForPolicy(cfg, file);
    if (opt_.critic_warmup < 0 && file.policy_version > 0 && !opt_.from_scratch)
      cfg.critic_warmup_updates = kWarmupFromTrainedPolicy;
  }
  if (opt_.critic_warmup >= 0) cfg.critic_warmup_updates = opt_.critic_warmup;
  if (cfg.critic_warmup_updates > 0)
    spdlog::info("the first {} updates fit only the critic (the policy file carries no critic)",
                 cfg.critic_warmup_updates);
  EnvSpec spec;
  spec.num_envs = 1;
  spec.num_agents = n_;
  spec.obs_dim = obs_dim_;
  spec.state_dim = state_dim_;
  for (const auto& b : agents::ObservationLayout(n_, sc_.env.observation))
    spec.obs_layout.push_back({b.name, b.dim});
  trainer_ = std::make_unique<Trainer>(cfg, spec);
  residual_ = cfg.scripted_base;
  if (!init.empty()) {
    if (opt_.from_scratch) {
      // Fresh weights, but the observation statistics the agents hold.
      agents::PolicyFile fresh = trainer_->MakePolicyFile();
      fresh.obs_mean = file.obs_mean;
      fresh.obs_std = file.obs_std;
      fresh.obs_clip = file.obs_clip;
      // A new weight set: a new version, above the one the agents hold (they refuse older
      // versions and the held version with other weights).
      fresh.policy_version = file.policy_version + 1;
      trainer_->LoadActor(fresh);
    } else {
      trainer_->LoadActor(file);
    }
    spdlog::info("actor from {}{} (version {})", init, opt_.from_scratch ? " (fresh weights)" : "",
                 trainer_->num_updates());
  }
}

void TrainerNode::ExportInitial(const std::string& path) const { trainer_->ExportPolicy(path); }

bool TrainerNode::Check(const bus::Transition& t, std::int64_t now_ns) {
  using runtime::RejectReason;
  const std::size_t S = static_cast<std::size_t>(state_dim_);
  const char* why = nullptr;
  RejectReason reason = RejectReason::kNone;
  auto refuse = [&](RejectReason r, const char* text) {
    reason = r;
    why = text;
  };
  // PPO's ratio needs the behaviour policy's log-probability of the action, and the version that
  // produced it must be one this trainer published: anything else cannot be trained on.
  if (std::isnan(t.log_prob))
    refuse(RejectReason::kNoLogProb,
           "no log-probability (the action was not sampled from a policy)");
  else if (t.policy_version > static_cast<std::uint64_t>(trainer_->num_updates()))
    refuse(RejectReason::kUnknownVersion, "policy version newer than any this trainer published");
  else if (t.agent_id >= static_cast<std::uint32_t>(n_))
    refuse(RejectReason::kBadId, "unknown agent");
  else if (t.obs.size() != static_cast<std::size_t>(obs_dim_))
    refuse(RejectReason::kBadSize, "observation size");
  else if (t.global_state.size() != S && !(t.truncated && t.global_state.size() == 2 * S))
    refuse(RejectReason::kBadSize, "global_state size");
  else if (!AllFinite(t.obs) || !AllFinite(t.global_state) || !std::isfinite(t.log_prob) ||
           !std::isfinite(t.reward))
    refuse(RejectReason::kNonFinite, "non-finite value");
  else if (std::any_of(t.action.begin(), t.action.end(),
                       [](float a) { return !(std::abs(a) <= 1.0f + 1e-6f); }))
    refuse(RejectReason::kActionRange, "action outside [-1, 1]");
  else if (std::any_of(t.base_action.begin(), t.base_action.end(),
                       [](float a) { return !(std::abs(a) <= 1.0f + 1e-6f); }))
    refuse(RejectReason::kActionRange, "base action outside [-1, 1]");
  else if (!runtime::PlausibleStamp(sc_, t.header.gen_time_ns, now_ns))
    refuse(RejectReason::kFutureStamp, "generation stamp in the future");
  if (!why) return true;
  rejected_.Add(reason);
  if (rejected_.total() <= 5)
    spdlog::warn("transition of agent {} episode {} step {} rejected: {} (obs {}, global_state {})",
                 t.agent_id, t.episode_id, t.step, why, t.obs.size(), t.global_state.size());
  return false;
}

bool TrainerNode::ToSequence(std::vector<bus::Transition>& steps, AgentSequence* out) {
  std::sort(steps.begin(), steps.end(),
            [](const bus::Transition& a, const bus::Transition& b) { return a.step < b.step; });
  steps.erase(std::unique(steps.begin(), steps.end(),
                          [](const bus::Transition& a, const bus::Transition& b) {
                            return a.step == b.step;
                          }),
              steps.end());
  std::size_t n = 1;
  while (n < steps.size() && steps[n].step == steps[0].step + n) ++n;
  if (n < steps.size()) {
    ++dropped_gap_;
    steps.resize(n);
  }
  const std::uint64_t version = steps.front().policy_version;
  const auto current = static_cast<std::uint64_t>(trainer_->num_updates());
  if (version + static_cast<std::uint64_t>(opt_.max_lag) < current) {
    ++dropped_stale_;
    return false;
  }
  const std::size_t S = static_cast<std::size_t>(state_dim_);
  AgentSequence s;
  s.starts_episode = steps.front().step == 0;
  for (const auto& t : steps) {
    s.obs.insert(s.obs.end(), t.obs.begin(), t.obs.end());
    s.actions.insert(s.actions.end(), t.action.begin(), t.action.end());
    if (residual_) s.bases.insert(s.bases.end(), t.base_action.begin(), t.base_action.end());
    s.log_probs.push_back(t.log_prob);
    s.rewards.push_back(t.reward);
    s.states.insert(s.states.end(), t.global_state.begin(), t.global_state.begin() + S);
  }
  const bus::Transition& last = steps.back();
  s.terminated = last.terminated;
  s.truncated = last.truncated && !last.terminated;
  if (last.global_state.size() == 2 * S)
    s.final_state.assign(last.global_state.begin() + S, last.global_state.end());
  *out = std::move(s);
  ready_versions_.push_back(version);
  return true;
}

void TrainerNode::Publish(bus::TopicPublisher<bus::PolicyWeights>& pub) {
  const agents::PolicyFile f = trainer_->MakePolicyFile();
  bus::PolicyWeights w;
  w.header = {runtime::kTrainerNodeId, weights_seq_++, runtime::WallNowNs()};
  w.version = static_cast<std::uint64_t>(f.policy_version);
  w.config_hash = f.config_hash;
  for (const auto& t : f.tensors) {
    bus::Tensor bt;
    bt.name = t.name;
    for (auto d : t.shape) bt.shape.push_back(static_cast<std::int32_t>(d));
    bt.data = t.data;
    w.tensors.push_back(std::move(bt));
  }
  pub.Publish(w);
}

void TrainerNode::Update(bus::TopicPublisher<bus::PolicyWeights>& pub) {
  if (ready_.empty()) return;
  std::int64_t steps = 0;
  for (const auto& s : ready_) steps += static_cast<std::int64_t>(s.log_probs.size());
  const std::set<std::uint64_t> versions(ready_versions_.begin(), ready_versions_.end());
  const UpdateStats st = trainer_->UpdateFromSequences(ready_);
  // Saved before it is published: a version out on the bus is always one a resumed trainer has.
  fs::create_directories(opt_.output);
  trainer_->SaveCheckpoint((fs::path(opt_.output) / "checkpoint.pt").string());
  trainer_->ExportPolicy((fs::path(opt_.output) / "latest.policy").string());
  Publish(pub);
  nlohmann::json j = {{"update", st.update},
                      {"version", trainer_->num_updates()},
                      {"sequences", ready_.size()},
                      {"steps", steps},
                      {"behaviour_versions", std::vector<std::uint64_t>(versions.begin(), versions.end())},
                      {"mean_reward", st.mean_reward},
                      {"episode_return", st.episode_return},
                      {"policy_loss", st.policy_loss},
                      {"value_loss", st.value_loss},
                      {"entropy", st.entropy},
                      {"approx_kl", st.approx_kl},
                      {"clip_fraction", st.clip_fraction},
                      {"critic_only", st.critic_only},
                      {"sequence_max_abs_log_ratio", st.sequence_max_abs_log_ratio},
                      {"initial_max_abs_log_ratio", st.initial_max_abs_log_ratio},
                      {"rejected", rejected_.total()},
                      {"rejected_no_log_prob", rejected_[runtime::RejectReason::kNoLogProb]},
                      {"rejected_by_reason", rejected_.ByName()},
                      {"dropped_stale", dropped_stale_},
                      {"dropped_gap", dropped_gap_},
                      {"joined_late", joined_late_},
                      {"seconds", st.seconds}};
  AddBuildInfo(j);
  std::ofstream(fs::path(opt_.output) / "progress.jsonl", std::ios::app) << j.dump() << "\n";
  spdlog::info(
      "update {} -> version {}: {} sequences, {} steps (behaviour versions {}), reward "
      "{:.3f}, pl {:.4f} vl {:.4f} kl {:.5f}, max |dlogp| {:.2g}, {:.2f} s; rejected {}",
      st.update, trainer_->num_updates(), ready_.size(), steps, j["behaviour_versions"].dump(),
      st.mean_reward, st.policy_loss, st.value_loss, st.approx_kl, st.sequence_max_abs_log_ratio,
      st.seconds, rejected_.total());
  ready_.clear();
  ready_versions_.clear();
}

void RequireTrainableAgents(const runtime::Scenario& sc) {
  if (sc.Scripted())
    throw ConfigError("system.policy", "scripted agents publish no log-probabilities, so their "
                                       "transitions cannot be trained on; give a policy file "
                                       "(--export-init writes a fresh one)");
  if (!sc.system.online_training)
    spdlog::warn("system.online_training is false: the agents act with their mean action and "
                 "publish no log-probabilities; every transition will be rejected");
}

int TrainerNode::Run(bus::Bus& bus) {
  auto episode_sub = bus.Subscriber<bus::Episode>(bus::kTopicEpisode);
  auto transition_sub = bus.Subscriber<bus::Transition>(bus::kTopicTransition);
  auto weights_pub = bus.Publisher<bus::PolicyWeights>(bus::kTopicPolicyWeights);
  fs::create_directories(opt_.output);
  const fs::path checkpoint = fs::path(opt_.output) / "checkpoint.pt";
  if (opt_.resume && fs::exists(checkpoint)) {
    trainer_->LoadCheckpoint(checkpoint.string());
    spdlog::info("trainer: resumed from {} at version {}", checkpoint.string(),
                 trainer_->num_updates());
  } else {
    if (opt_.resume) spdlog::info("trainer: --resume, but no {} yet; starting fresh",
                                  checkpoint.string());
    // A fresh run: an earlier run's checkpoint is not this run's to resume from.
    fs::remove(fs::path(opt_.output) / "progress.jsonl");
    fs::remove(checkpoint);
  }
  Publish(weights_pub);  // the starting weights (transient-local: agents get them on joining)
  spdlog::info("trainer: {} agents, obs {}, global state {}, version {}, update every {} episode(s)",
               n_, obs_dim_, state_dim_, trainer_->num_updates(), opt_.batch_episodes);
  const auto idle = std::chrono::duration<double>(sc_.system.settle_s * 6 + 30);
  const auto grace = std::chrono::duration<double>(opt_.grace_s);
  auto idle_deadline = Clock::now() + idle;
  std::map<std::uint32_t, Clock::time_point> ended;  // episode id -> when its end was seen
  std::set<std::uint32_t> flushed;
  const auto last_id = static_cast<std::uint32_t>(sc_.system.episodes - 1);
  std::uint64_t received = 0, accepted = 0;
  runtime::EpisodeGate gate(sc_);
  while (!runtime::StopRequested()) {
    if (Clock::now() > idle_deadline) {
      spdlog::error("trainer: no episode activity for too long; is datri-target running?");
      return 1;
    }
    for (const auto& e : episode_sub.Take()) {
      if (const auto why = gate.Check(e, runtime::WallNowNs());
          why != runtime::RejectReason::kNone) {
        rejected_.Add(why);
        if (rejected_[why] <= 3)
          spdlog::warn("trainer: Episode message refused ({}): episode {} phase {} from node {}",
                       runtime::RejectReasonName(why), e.episode_id, e.phase, e.header.source_id);
        continue;
      }
      idle_deadline = Clock::now() + idle;
      if (e.phase == static_cast<std::uint8_t>(bus::EpisodePhase::kStart) &&
          runtime::JoinedUnderWay(sc_, e, started_ns_) && late_.insert(e.episode_id).second) {
        spdlog::warn("trainer: joined episode {} after its start; its transitions are dropped",
                     e.episode_id);
        std::erase_if(open_, [&](const auto& o) { return o.first.first == e.episode_id; });
      }
      if (e.phase == static_cast<std::uint8_t>(bus::EpisodePhase::kEnd) && !ended.count(e.episode_id))
        ended[e.episode_id] = Clock::now();
    }
    const std::int64_t now_ns = runtime::WallNowNs();
    for (auto& t : transition_sub.Take()) {
      ++received;
      idle_deadline = Clock::now() + idle;
      if (!Check(t, now_ns)) continue;
      ++accepted;
      if (late_.count(t.episode_id)) {
        ++joined_late_;
        continue;
      }
      if (flushed.count(t.episode_id)) {
        ++after_end_;
        continue;
      }
      Open& o = open_[{t.episode_id, t.agent_id}];
      if (o.complete) {
        ++after_end_;  // after the agent's terminal transition
        continue;
      }
      const bool done = t.terminated || t.truncated;
      o.steps.push_back(std::move(t));
      if (done) {
        o.complete = true;
        AgentSequence s;
        if (ToSequence(o.steps, &s)) ready_.push_back(std::move(s));
        o.steps.clear();
      }
    }
    // Episodes whose end is older than the grace period: the remaining open sequences end here.
    for (const auto& [id, when] : ended) {
      if (flushed.count(id) || Clock::now() - when < grace) continue;
      for (auto it = open_.begin(); it != open_.end();) {
        if (it->first.first != id) {
          ++it;
          continue;
        }
        if (!it->second.complete && !it->second.steps.empty()) {
          AgentSequence s;
          if (ToSequence(it->second.steps, &s)) ready_.push_back(std::move(s));
        }
        it = open_.erase(it);
      }
      flushed.insert(id);
    }
    if (ready_.size() >= static_cast<std::size_t>(opt_.batch_episodes * n_)) Update(weights_pub);
    if (flushed.count(last_id)) {
      Update(weights_pub);
      spdlog::info(
          "trainer: done after {} episodes: {} transitions, {} rejected ({} without a "
          "log-probability), {} after the end, {} stale sequences, {} with gaps; "
          "version {}",
          sc_.system.episodes, received, rejected_.total(),
          rejected_[runtime::RejectReason::kNoLogProb], after_end_, dropped_stale_, dropped_gap_,
          trainer_->num_updates());
      if (rejected_.total() > 0)
        spdlog::info("trainer: rejected by reason: {}", rejected_.Summary());
      if (received > 0 && accepted == 0)
        spdlog::error("trainer: every transition was rejected; nothing was trained");
      return 0;
    }
    transition_sub.WaitFor(std::chrono::milliseconds(2));
  }
  return 130;
}

}  // namespace datri::trainer
