#include "agents/node/agent_node.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <thread>

#include <spdlog/spdlog.h>

#include "agents/core/base/config_error.h"
#include "agents/core/camera.h"
#include "agents/core/detection.h"
#include "agents/core/dynamics.h"
#include "agents/core/scripted_policy.h"
#include "agents/world/global_state.h"
#include "agents/world/seeds.h"
#include "agents/world/tracking.h"
#include "idl/runtime/policy_weights.h"

namespace datri::agents {

using Clock = std::chrono::steady_clock;
using world::CurriculumDim;

namespace {
constexpr int kNoisy = 0, kClean = 1;
}  // namespace

AgentNode::AgentNode(const runtime::Scenario& scenario, bus::Bus& bus, int id)
    : sc_(scenario),
      id_(id),
      n_(scenario.env.num_agents),
      emulated_(scenario.system.network == runtime::Network::kEmulated),
      episode_sub_(bus.Subscriber<bus::Episode>(bus::kTopicEpisode)),
      target_sub_(bus.Subscriber<bus::TargetState>(bus::kTopicTargetState)),
      raw_state_sub_(bus.Subscriber<bus::AgentState>(bus::kTopicAgentState)),
      raw_det_sub_(bus.Subscriber<bus::Detection>(bus::kTopicDetection)),
      state_pub_(bus.Publisher<bus::AgentState>(bus::kTopicAgentState)),
      det_pub_(bus.Publisher<bus::Detection>(bus::kTopicDetection)),
      transition_pub_(bus.Publisher<bus::Transition>(bus::kTopicTransition)),
      episode_gate_(scenario) {
  if (id < 0 || id >= n_)
    throw datri::ConfigError("--id", "must be in [0, env.num_agents - 1 = " + std::to_string(n_ - 1) + "]");
  if (emulated_) {
    // Only this agent's links (its partition), not the whole team's.
    const std::string own = bus::LinkPartition(static_cast<std::uint32_t>(id));
    using bus::LinkAgentState, bus::LinkDetection;
    link_state_sub_[kNoisy].emplace(bus.Subscriber<LinkAgentState>(bus::kTopicLinkAgentState, own));
    link_det_sub_[kNoisy].emplace(bus.Subscriber<LinkDetection>(bus::kTopicLinkDetection, own));
    link_state_sub_[kClean].emplace(
        bus.Subscriber<LinkAgentState>(bus::kTopicLinkCleanAgentState, own));
    link_det_sub_[kClean].emplace(bus.Subscriber<LinkDetection>(bus::kTopicLinkCleanDetection, own));
  }
  if (sc_.system.lockstep) step_done_sub_.emplace(bus.Subscriber<bus::StepDone>(bus::kTopicStepDone));
  if (sc_.env.observation.use_track)
    track_sub_.emplace(bus.Subscriber<bus::TargetTrack>(bus::kTopicTargetTrack));
  if (sc_.system.online_training) {
    gstate_.assign(static_cast<std::size_t>(world::GlobalStateDim(n_)), 0.0f);
    prev_gstate_ = gstate_;
  }
  if (!sc_.Scripted()) {
    policy_file_ = ReadPolicyFile(sc_.PolicyPath());
    policy_ = Policy::FromFile(policy_file_, sc_.PolicyPath());
    const int want = ObservationDim(n_, sc_.env.observation);
    if (policy_->obs_dim() != want)
      throw datri::ConfigError("system.policy", "policy observation size " +
                                             std::to_string(policy_->obs_dim()) +
                                             " does not match the scenario's " + std::to_string(want));
    const std::string mismatch =
        PolicyLayoutMismatch(policy_->obs_layout(), ObservationLayout(n_, sc_.env.observation));
    if (!mismatch.empty())
      throw datri::ConfigError("system.policy",
                               mismatch +
                                   " (check env.observation.monocular_fallback and use_track)");
    hidden_.assign(static_cast<std::size_t>(policy_->hidden_size()), 0.0f);
  }
  sample_ = sc_.system.online_training || !sc_.system.deterministic;
  if (sc_.system.online_training)
    weights_sub_.emplace(bus.Subscriber<bus::PolicyWeights>(bus::kTopicPolicyWeights));
  const int fd = FrameDim(n_, sc_.env.observation);
  frame_.assign(static_cast<std::size_t>(fd), 0.0f);
  obs_.assign(static_cast<std::size_t>(ObservationDim(n_, sc_.env.observation)), 0.0f);
  prev_obs_ = obs_;
  stack_ = std::make_unique<FrameStack>(fd, sc_.env.observation.stack_k, sc_.env.observation.stack_skip);
  ego_ = std::make_unique<world::RecordStream>(sc_.env.channel.ego, 0);
}

bool AgentNode::Valid(std::uint32_t agent, std::uint32_t episode) const {
  return in_episode_ && episode == episode_.episode_id && agent < static_cast<std::uint32_t>(n_);
}

template <class M>
runtime::RejectReason AgentNode::Malformed(std::uint32_t agent, const M& m) const {
  if (agent >= static_cast<std::uint32_t>(n_)) return runtime::RejectReason::kBadId;
  return runtime::Inspect(sc_, m, runtime::WallNowNs());
}

// Around an episode boundary well-formed messages arrive for the neighbouring episode: the
// ended one's are still in flight (held by the channel for their latency), and a teammate that
// started the next one first already publishes it. They are dropped without counting as
// rejected; everything else that is dropped counts.
void AgentNode::Drop(std::uint32_t episode, runtime::RejectReason why) {
  const std::uint32_t cur = episode_.episode_id;
  const bool boundary = episode + 1 == cur || episode == cur + 1 || (!in_episode_ && episode == cur);
  if (why == runtime::RejectReason::kNone && boundary) {
    ++boundary_;
  } else {
    rejected_.Add(why == runtime::RejectReason::kNone ? runtime::RejectReason::kOtherEpisode : why);
  }
}

bool AgentNode::FollowEpisode(const bus::Episode& ep) {
  const runtime::RejectReason why = episode_gate_.Check(ep, runtime::WallNowNs());
  if (why == runtime::RejectReason::kNone) return true;
  rejected_.Add(why);
  if (rejected_[why] <= 3)
    spdlog::warn("agent {}: Episode message refused ({}): episode {} phase {} from node {}", id_,
                 runtime::RejectReasonName(why), ep.episode_id, ep.phase, ep.header.source_id);
  return false;
}

bool AgentNode::JoinedLate(const bus::Episode& ep) {
  if (late_skipped_.count(ep.episode_id) > 0) return true;
  if (!runtime::JoinedUnderWay(sc_, ep, started_ns_)) return false;
  late_skipped_.insert(ep.episode_id);
  spdlog::warn("agent {}: joined episode {} {:.1f} s after its start; sitting it out", id_,
               ep.episode_id, (started_ns_ - ep.start_time_ns) * 1e-9);
  return true;
}

void AgentNode::ApplyWeights() {
  if (weights_sub_) {
    for (auto& w : weights_sub_->Take()) {
      // Only the trainer's weights; a foreign sample must not displace a pending genuine one.
      if (w.header.source_id != runtime::kTrainerNodeId) {
        rejected_.Add(runtime::RejectReason::kForeignSource);
        spdlog::warn("agent {}: PolicyWeights version {} from node {}, not the trainer; ignored",
                     id_, w.version, w.header.source_id);
        continue;
      }
      // The trainer stamps weights on the wall clock, in lockstep too.
      if (!runtime::PlausibleWallStamp(w.header.gen_time_ns, runtime::WallNowNs())) {
        rejected_.Add(runtime::RejectReason::kFutureStamp);
        spdlog::warn("agent {}: PolicyWeights version {} stamped in the future; ignored", id_,
                     w.version);
        continue;
      }
      pending_weights_ = std::move(w);
    }
  }
  if (!pending_weights_ || !policy_) return;
  runtime::WeightsCheck c = runtime::CheckPolicyWeights(policy_file_, *pending_weights_);
  pending_weights_.reset();
  if (c.verdict == runtime::WeightsVerdict::kSame) return;
  if (c.verdict != runtime::WeightsVerdict::kApply) {
    rejected_.Add(runtime::RejectReason::kPolicyWeights);
    spdlog::warn("{}; ignored", c.why);
    return;
  }
  policy_ = Policy::FromFile(c.file, "PolicyWeights");
  policy_file_ = std::move(c.file);
  spdlog::info("applied policy version {}", policy_file_.policy_version);
}

// `ep` passed the gate (FollowEpisode): the scenario's agent count, a level in [0, 1].
void AgentNode::StartEpisode(const bus::Episode& ep) {
  ApplyWeights();
  episode_ = ep;
  in_episode_ = true;
  clock_ = {ep.start_time_ns, sc_.system.time_scale};
  levels_ = runtime::PinnedLevels(ep.curriculum_level);
  target::TargetMotion motion(sc_.env.target);
  std::array<AgentState, kMaxAgents> spawn{};
  std::array<DynamicsParams, kMaxAgents> dyn{};
  runtime::SpawnFromSeed(sc_.env, ep.seed, ep.curriculum_level, motion, spawn.data(), dyn.data());
  state_ = spawn[id_];
  dyn_ = dyn[id_];
  rng_ = world::PolicyRng(ep.seed, id_);
  ego_->Reset(world::StreamSeed(ep.seed, id_, id_));
  ego_->SetDelayScale(Level(levels_, CurriculumDim::kCommDelay));
  ego_->SetDropScale(Level(levels_, CurriculumDim::kCommDropout));
  held_ = {};
  for (auto& p : pairing_) p.Clear();
  truth_.clear();
  pruned_ = {};
  tracks_.clear();
  announced_.clear();
  arrived_.clear();
  lost_s_ = {};
  last_step_ = -1;
  action_ = prev_action_ = Action{};
  std::fill(hidden_.begin(), hidden_.end(), 0.0f);
  // Readiness: the spawn state as step 0.
  bus::AgentState m = runtime::AgentStateMsg(state_);
  m.header = {static_cast<std::uint32_t>(id_), state_seq_++, runtime::StampNs(sc_, 0)};
  m.agent_id = static_cast<std::uint32_t>(id_);
  m.episode_id = ep.episode_id;
  m.step = 0;
  state_pub_.Publish(m);
}

void AgentNode::TakeRaw(const bus::AgentState& s) {
  if (s.agent_id == static_cast<std::uint32_t>(id_)) return;
  const runtime::RejectReason why = Malformed(s.agent_id, s);
  if (why != runtime::RejectReason::kNone || !Valid(s.agent_id, s.episode_id)) {
    Drop(s.episode_id, why);
    return;
  }
  if (static_cast<std::int32_t>(s.step) < last_step_) return;  // a step already taken
  StepTruth& t = truth_[s.step];
  t.state[s.agent_id] = runtime::AgentStateFromMsg(s);
  t.has_state[s.agent_id] = true;
  if (!emulated_ && s.step > 0) pairing_[kNoisy].Add(s);
}

void AgentNode::TakeRaw(const bus::Detection& d) {
  if (d.agent_id == static_cast<std::uint32_t>(id_)) return;
  const runtime::RejectReason why = Malformed(d.agent_id, d);
  if (why != runtime::RejectReason::kNone || !Valid(d.agent_id, d.episode_id)) {
    Drop(d.episode_id, why);
    return;
  }
  if (!emulated_) pairing_[kNoisy].Add(d);
  if (static_cast<std::int32_t>(d.step) < last_step_) return;
  StepTruth& t = truth_[d.step];
  Detection& det = t.det[d.agent_id];
  det = Detection{};
  det.valid = d.valid;
  det.u = d.u;
  det.v = d.v;
  det.w_px = d.w_px;
  det.h_px = d.h_px;
  t.has_det[d.agent_id] = true;
}

void AgentNode::TakeLinks(int path) {
  // A link message is well formed when it names a teammate as source and carries its record.
  auto malformed = [&](std::uint32_t src, const auto& msg) {
    if (src != msg.agent_id || src == static_cast<std::uint32_t>(id_))
      return runtime::RejectReason::kBadId;
    return Malformed(src, msg);
  };
  auto count = [&](std::int64_t release_ns, int topic) {
    if (!sc_.system.lockstep) return;
    ++arrived_[runtime::StepOfStamp(sc_.env, release_ns)][static_cast<std::size_t>(topic)];
  };
  for (const auto& l : link_state_sub_[path]->Take()) {
    if (l.dst_id != static_cast<std::uint32_t>(id_)) continue;
    const runtime::RejectReason why = malformed(l.src_id, l.state);
    if (why != runtime::RejectReason::kNone || !Valid(l.src_id, l.state.episode_id)) {
      Drop(l.state.episode_id, why);
      continue;
    }
    count(l.release_time_ns, 2 * path);
    pairing_[path].Add(l.state);
  }
  for (const auto& l : link_det_sub_[path]->Take()) {
    if (l.dst_id != static_cast<std::uint32_t>(id_)) continue;
    const runtime::RejectReason why = malformed(l.src_id, l.detection);
    if (why != runtime::RejectReason::kNone || !Valid(l.src_id, l.detection.episode_id)) {
      Drop(l.detection.episode_id, why);
      continue;
    }
    count(l.release_time_ns, 2 * path + 1);
    pairing_[path].Add(l.detection);
  }
}

void AgentNode::Accept(int path, const bus::AgentState& s, const bus::Detection& d) {
  const AgentRecord r = runtime::RecordFromMessages(s, d);
  const std::int64_t gen = runtime::HeldStamp(sc_, s.header.gen_time_ns, runtime::WallNowNs());
  auto hold = [&](int p, const AgentRecord& rec) {
    Held& h = held_[static_cast<std::size_t>(p)][s.agent_id];
    if (h.has && gen < h.gen_ns) return;  // sample-and-hold keeps the newest generation
    h = {rec, true, gen, s.step};
  };
  if (emulated_) {
    hold(path, r);
  } else {
    // Direct: the raw record is the clean path; its noisy path is the world's, drawn here.
    hold(kClean, r);
    hold(kNoisy, world::NoisyRecord(sc_.env, levels_, r, episode_.seed, static_cast<int>(s.agent_id),
                                    static_cast<int>(s.step), pose_noise_[s.agent_id]));
  }
}

void AgentNode::TakeTracks() {
  if (!track_sub_) return;
  for (const auto& m : track_sub_->Take()) {
    const runtime::RejectReason why = runtime::Inspect(sc_, m, runtime::WallNowNs());
    if (why != runtime::RejectReason::kNone || !in_episode_ ||
        m.episode_id != episode_.episode_id) {
      Drop(m.episode_id, why);
      continue;
    }
    if (m.step > episode_.steps) {
      rejected_.Add(runtime::RejectReason::kBadStep);
      continue;
    }
    estimator::TrackEstimate& t = tracks_[m.step];
    t.valid = m.valid;
    for (int c = 0; c < 3; ++c) {
      t.p_W[c] = m.p_W[c];
      t.v_W[c] = m.v_W[c];
    }
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) t.cov(a, b) = m.cov[static_cast<std::size_t>(a * 6 + b)];
    t.newest_age_s = world::TrackAgeFromWireNs(m.newest_age_ns);
    t.applied = static_cast<std::int64_t>(m.applied);
  }
}

TrackView AgentNode::TrackAt(std::uint32_t step) const {
  // The newest track of a step before this one (the simulator's: that of step k - 1).
  auto it = tracks_.lower_bound(step);
  if (it == tracks_.begin()) return {};
  --it;
  return world::TrackForView(sc_.env, it->second, static_cast<int>(it->first),
                             static_cast<int>(step));
}

void AgentNode::ReadTeammates() {
  TakeTracks();
  for (const auto& s : raw_state_sub_.Take()) TakeRaw(s);
  for (const auto& d : raw_det_sub_.Take()) TakeRaw(d);
  if (step_done_sub_)
    for (const auto& m : step_done_sub_->Take())
      if (m.dst_id == static_cast<std::uint32_t>(id_) && in_episode_ &&
          m.episode_id == episode_.episode_id)
        announced_[m.step] = m.released;
  if (emulated_) {
    TakeLinks(kNoisy);
    TakeLinks(kClean);
  }
  for (int path = 0; path < (emulated_ ? 2 : 1); ++path)
    pairing_[path].Drain([&](const bus::AgentState& s, const bus::Detection& d) { Accept(path, s, d); });
}

bool AgentNode::LockstepComplete(std::uint32_t step) const {
  // The estimator tracks from step 1 on: the view of step k >= 2 observes its track of k - 1.
  if (track_sub_ && step >= 2 && tracks_.count(step - 1) == 0) return false;
  auto t = truth_.find(step);
  if (t == truth_.end()) return n_ == 1;
  for (int j = 0; j < n_; ++j)
    if (j != id_ && (!t->second.has_state[j] || !t->second.has_det[j])) return false;
  auto a = announced_.find(step);
  if (a == announced_.end()) return false;
  const auto r = arrived_.find(step);
  const std::array<std::uint32_t, 4> none{};
  const auto& got = r == arrived_.end() ? none : r->second;
  for (std::uint32_t c : got)
    if (c != a->second) return false;
  return true;
}

// Teammate j's true state at `step`: that step's when it is in, else the latest before it.
const AgentState& AgentNode::MateTruth(int j, std::uint32_t step) const {
  static const AgentState kNone{};
  const AgentState* best = pruned_.has_state[j] ? &pruned_.state[j] : &kNone;
  for (auto it = truth_.begin(); it != truth_.end() && it->first <= step; ++it)
    if (it->second.has_state[j]) best = &it->second.state[j];
  return *best;
}

bool AgentNode::MateDetValid(int j, std::uint32_t step) const {
  bool valid = !pruned_.has_det[j] || pruned_.det[j].valid;  // one never heard of is not lost
  for (auto it = truth_.begin(); it != truth_.end() && it->first <= step; ++it)
    if (it->second.has_det[j]) valid = it->second.det[j].valid;
  return valid;
}

void AgentNode::EncodeCriticState(const Detection& own_det, const bus::TargetState& ts,
                                  const AgentView& view) {
  std::array<AgentState, kMaxAgents> agents{};
  std::array<Detection, kMaxAgents> dets{};
  const auto it = truth_.find(ts.step);
  for (int j = 0; j < n_; ++j) {
    agents[j] = j == id_ ? state_ : MateTruth(j, ts.step);
    if (j == id_) dets[j] = own_det;
    else if (it != truth_.end() && it->second.has_det[j]) dets[j] = it->second.det[j];
  }
  target::TargetState truth;
  truth.p_W = {ts.p_W[0], ts.p_W[1], ts.p_W[2]};
  truth.v_W = {ts.v_W[0], ts.v_W[1], ts.v_W[2]};
  const double elapsed = episode_.steps > 0 ? static_cast<double>(ts.step) / episode_.steps : 0.0;
  world::EncodeGlobalState(sc_.env, id_, agents.data(), dets.data(), truth, view, elapsed,
                           gstate_.data());
}

void AgentNode::PublishTransition(const bus::TargetState& ts, double reward, bool terminated,
                                  bool truncated) {
  bus::Transition tr;
  tr.header = {static_cast<std::uint32_t>(id_), tr_seq_++, runtime::StampNs(sc_, ts.step)};
  tr.agent_id = static_cast<std::uint32_t>(id_);
  tr.episode_id = episode_.episode_id;
  tr.step = ts.step - 1;
  tr.obs = prev_obs_;
  for (std::size_t a = 0; a < kActionDim; ++a) tr.action[a] = static_cast<float>(action_[a]);
  tr.base_action = base_action_;
  tr.log_prob = log_prob_;
  tr.reward = static_cast<float>(reward);
  tr.terminated = terminated;
  tr.truncated = truncated;
  tr.policy_version = policy_ ? static_cast<std::uint64_t>(policy_->policy_version()) : 0;
  if (!gstate_.empty()) {
    tr.global_state = prev_gstate_;
    if (tr.truncated) tr.global_state.insert(tr.global_state.end(), gstate_.begin(), gstate_.end());
  }
  transition_pub_.Publish(tr);
}

void AgentNode::StepTo(const bus::TargetState& ts) {
  const world::EnvConfig& c = sc_.env;
  const int k = static_cast<int>(ts.step);
  if (k <= last_step_) return;  // duplicate or reordered
  if (k > 0) {
    SanitizeAction(action_);
    // Steps missed on the wire are integrated with the held action.
    for (int s = last_step_ < 0 ? 0 : last_step_; s < k; ++s) Step(state_, action_, dyn_, c.dt_s);
  }
  last_step_ = k;
  const double t = world::StepTimeS(c, k);
  const Eigen::Vector3d p_T(ts.p_W[0], ts.p_W[1], ts.p_W[2]);
  const world::Perception p = world::PerceiveAgent(c, levels_, state_, p_T, episode_.seed, id_, k,
                                                      occlusion_);
  const std::int64_t now_ns = runtime::WallNowNs();
  const std::int64_t stamp = runtime::StampNs(sc_, ts.step);

  bus::AgentState sm = runtime::AgentStateMsg(state_);
  sm.header = {static_cast<std::uint32_t>(id_), state_seq_++, stamp};
  sm.agent_id = static_cast<std::uint32_t>(id_);
  sm.episode_id = episode_.episode_id;
  sm.step = ts.step;
  bus::Detection dm = runtime::DetectionMsg(p.detection, p.pose, p.intrinsics);
  dm.header = {static_cast<std::uint32_t>(id_), det_seq_++, stamp};
  dm.agent_id = sm.agent_id;
  dm.episode_id = sm.episode_id;
  dm.step = ts.step;
  state_pub_.Publish(sm);
  det_pub_.Publish(dm);

  // Own record through the ego stream (simulated time of the step).
  const AgentRecord noisy = world::NoisyRecord(c, levels_, p.clean, episode_.seed, id_, k,
                                               pose_noise_[static_cast<std::size_t>(id_)]);
  const world::RecordPair rec = world::EgoPair(p.clean, noisy);
  world::OfferRecord(*ego_, k, t, t, rec, rec);
  ego_->Advance(t);

  ReadTeammates();
  if (sc_.system.lockstep &&
      !runtime::WaitLockstep(
          sc_, [&] { return LockstepComplete(ts.step); },
          [&] {
            raw_state_sub_.WaitFor(std::chrono::microseconds(200));
            ReadTeammates();
          },
          "the channel and the teammates at step " + std::to_string(k)))
    return;

  const double no_data = c.channel.inter_agent.no_data_aoi_s;
  std::array<std::array<HeldRecord, kMaxAgents>, 2> in{};
  for (int path = 0; path < 2; ++path)
    for (int j = 0; j < n_; ++j) {
      const Held& h = held_[static_cast<std::size_t>(path)][static_cast<std::size_t>(j)];
      in[path][j] = {h.rec, h.has,
                     h.has ? runtime::HeldAoiS(sc_, clock_, ts.step, now_ns, h.gen_ns, h.gen_step)
                           : no_data};
    }
  const HeldRecord ego_noisy{ego_->held().noisy, ego_->has_data(), ego_->Aoi(t)};
  const HeldRecord ego_clean{ego_->held().clean, ego_->has_data(), ego_->Aoi(t)};
  AgentView v, cv;
  world::AssembleView(c, id_, ego_noisy, in[kNoisy].data(), action_, v);
  world::AssembleView(c, id_, ego_clean, in[kClean].data(), action_, cv, world::PrivilegedReward(c));
  if (track_sub_) v.track = TrackAt(ts.step);
  if (!gstate_.empty()) EncodeCriticState(p.detection, ts, v);  // s_k (critic only)

  if (k > 0) {
    // The episode's outcome at step k, from every agent's truth (as datri-target decides it).
    std::array<Eigen::Vector3d, kMaxAgents> pos;
    std::array<bool, kMaxAgents> valid{};
    for (int j = 0; j < n_; ++j) {
      pos[j] = j == id_ ? state_.p_W : MateTruth(j, ts.step).p_W;
      valid[j] = j == id_ ? p.detection.valid : MateDetValid(j, ts.step);
    }
    const world::StepOutcome o = world::EvaluateStep(c, pos.data(), valid.data(), k, lost_s_);
    const double r =
        world::AgentReward(c, levels_, v, cv, o.close[id_], action_, prev_action_, o.failed());
    PublishTransition(ts, r, o.failed(), o.truncated());
  }
  // Steps before this one are no longer needed for the outcome or the lockstep barrier.
  for (auto it = truth_.begin(); it != truth_.end() && it->first < ts.step; it = truth_.erase(it))
    for (int j = 0; j < n_; ++j) {
      if (it->second.has_state[j]) {
        pruned_.state[j] = it->second.state[j];
        pruned_.has_state[j] = true;
      }
      if (it->second.has_det[j]) {
        pruned_.det[j] = it->second.det[j];
        pruned_.has_det[j] = true;
      }
    }
  announced_.erase(announced_.begin(), announced_.upper_bound(ts.step));
  arrived_.erase(arrived_.begin(), arrived_.upper_bound(ts.step));
  // The newest track before this step is the only one a later step can still use.
  if (auto keep = tracks_.lower_bound(ts.step); keep != tracks_.begin())
    tracks_.erase(tracks_.begin(), std::prev(keep));

  // Observation o_k and the next action a_k.
  EncodeFrame(v, c.agent, c.observation, c.reward, frame_.data());
  if (k == 0) stack_->Reset(frame_.data());
  else stack_->Push(frame_.data());
  stack_->Write(obs_.data());
  prev_obs_ = obs_;
  prev_gstate_ = gstate_;
  prev_action_ = action_;
  if (!policy_) {
    const std::array<float, kActionDim> s = ScriptedStep(v, k);
    for (std::size_t i = 0; i < kActionDim; ++i) action_[i] = s[i];
    log_prob_ = kNoLogProb;
  } else {
    std::array<float, kActionDim> a{};
    // A residual policy corrects the scripted controller, which runs beside it with its memory.
    const bool residual = policy_->scripted_base();
    base_action_ = residual ? ScriptedStep(v, k) : std::array<float, kActionDim>{};
    const float* b = residual ? base_action_.data() : nullptr;
    if (sample_) {
      // The executed (clipped) action and its log-probability under the clipped Gaussian, the
      // convention the trainers evaluate (agents/core/policy.h, ClippedGaussianLogProb).
      log_prob_ =
          policy_->Sample(obs_.data(), hidden_.data(), rng_, a.data(), hidden_.data(), b);
    } else {
      policy_->Act(obs_.data(), hidden_.data(), a.data(), hidden_.data(), b);
      log_prob_ = kNoLogProb;
    }
    for (std::size_t i = 0; i < kActionDim; ++i) action_[i] = a[i];
  }
}

std::array<float, kActionDim> AgentNode::ScriptedStep(const AgentView& v, int k) {
  scripted_memory_.Sync(episode_.seed, k);
  const Action s = ScriptedAction(v, sc_.env.agent, sc_.env.reward, ScriptedConfig{}, &scripted_memory_);
  // Actions are single precision on every interface (Transition, the simulator's buffers).
  std::array<float, kActionDim> out{};
  for (std::size_t i = 0; i < kActionDim; ++i) out[i] = static_cast<float>(s[i]);
  return out;
}

int AgentNode::Run() {
  // Wait until the readers of the raw topics are there.
  // Readers of agent_state: target, estimator, every agent (this one too), the channel
  // (emulated); of detection: target, every agent, the channel (emulated) or the estimator
  // (direct). In lockstep datri-launch reads both (and the transitions) for the trace.
  const int trace = sc_.system.lockstep ? 1 : 0;
  const int want = 2 + n_ + (emulated_ ? 1 : 0) + trace;
  const int want_det = 2 + n_ + trace;
  {
    const auto deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s);
    while (Clock::now() < deadline && !runtime::StopRequested() &&
           (state_pub_.MatchedSubscribers() < want || det_pub_.MatchedSubscribers() < want_det ||
            ((sc_.system.online_training || trace) && transition_pub_.MatchedSubscribers() < 1)))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  spdlog::info("agent {}: {} readers of agent_state", id_, state_pub_.MatchedSubscribers());
  auto idle_deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s * 6 + 30);
  auto last_ready = Clock::now();
  while (!runtime::StopRequested()) {
    if (Clock::now() > idle_deadline) {
      spdlog::error("agent {}: no episode activity for too long; is datri-target running?", id_);
      return 1;
    }
    // Steps first: an episode's end is announced after its last step, which must be taken.
    if (in_episode_) {
      for (const auto& ts : target_sub_.Take()) {
        runtime::RejectReason why = runtime::Inspect(sc_, ts, runtime::WallNowNs());
        if (why == runtime::RejectReason::kNone && ts.episode_id == episode_.episode_id &&
            ts.step > episode_.steps)
          why = runtime::RejectReason::kBadStep;
        if (why != runtime::RejectReason::kNone || ts.episode_id != episode_.episode_id) {
          Drop(ts.episode_id, why);
          continue;
        }
        StepTo(ts);
        idle_deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s * 6 + 30);
      }
      // Repeat the readiness message until the episode's first step arrives.
      if (in_episode_ && last_step_ < 0 &&
          Clock::now() - last_ready > std::chrono::milliseconds(100)) {
        bus::AgentState m = runtime::AgentStateMsg(state_);
        m.header = {static_cast<std::uint32_t>(id_), state_seq_++, runtime::StampNs(sc_, 0)};
        m.agent_id = static_cast<std::uint32_t>(id_);
        m.episode_id = episode_.episode_id;
        state_pub_.Publish(m);
        last_ready = Clock::now();
      }
    } else {
      target_sub_.Take();
    }
    for (const auto& ep : episode_sub_.Take()) {
      if (!FollowEpisode(ep)) continue;
      if (ep.phase == static_cast<std::uint8_t>(bus::EpisodePhase::kStart)) {
        if (in_episode_ && ep.episode_id == episode_.episode_id) {
          // The master moved the start (late readiness): follow it before the first step.
          if (last_step_ < 0) clock_.start_ns = episode_.start_time_ns = ep.start_time_ns;
          continue;
        }
        if (static_cast<int>(ep.episode_id) < episodes_done_) continue;  // history replay
        if (JoinedLate(ep)) continue;
        StartEpisode(ep);
        last_ready = Clock::now();
        idle_deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s * 6 + 30);
      } else if (!in_episode_ && late_skipped_.count(ep.episode_id) > 0) {
        episodes_done_ = std::max(episodes_done_, static_cast<int>(ep.episode_id) + 1);
        if (episodes_done_ >= sc_.system.episodes) return 0;
      } else if (in_episode_ && ep.episode_id == episode_.episode_id) {
        in_episode_ = false;
        episodes_done_ = static_cast<int>(ep.episode_id) + 1;
        spdlog::info(
            "agent {}: episode {} ended ({} steps); rejected inputs so far {}{} "
            "(dropped at episode boundaries: {})",
            id_, ep.episode_id, ep.steps, rejected_.total(),
            rejected_.total() ? " [" + rejected_.Summary() + "]" : std::string(), boundary_);
        if (episodes_done_ >= sc_.system.episodes) {
          // Lockstep: the last transitions are reliable samples that the trace still has to
          // read; a writer destroyed before delivery would drop them.
          if (sc_.system.lockstep) std::this_thread::sleep_for(std::chrono::milliseconds(500));
          return 0;
        }
      }
    }
    target_sub_.WaitFor(std::chrono::microseconds(500));
  }
  return 130;
}

}  // namespace datri::agents
