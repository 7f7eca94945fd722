#include "agents/world/world.h"

#include <algorithm>
#include <cmath>

#include "agents/core/base/assert.h"
#include "agents/core/base/inline_vector.h"
#include "agents/world/seeds.h"
#include "agents/world/spawn.h"

namespace datri::world {

World::World(const EnvConfig& config)
    : config_(&config), target_(config.target), track_(config) {
  const int n = config.num_agents;
  DATRI_ASSERT(n >= 1 && n <= agents::kMaxAgents, "World: num_agents outside [1, kMaxAgents]");
  links_.reserve(static_cast<std::size_t>(n * n));
  for (int src = 0; src < n; ++src)
    for (int dst = 0; dst < n; ++dst)
      links_.emplace_back(src == dst ? config.channel.ego : config.channel.inter_agent, 0);
  view_.resize(static_cast<std::size_t>(n));
  clean_view_.resize(static_cast<std::size_t>(n));
  to_estimator_.reserve(static_cast<std::size_t>(n));
  for (int src = 0; src < n; ++src) to_estimator_.emplace_back(config.channel.inter_agent, 0);
}

void World::Reset(std::uint64_t episode_seed, const CurriculumLevels& levels) {
  const EnvConfig& c = *config_;
  const int n = c.num_agents;
  episode_seed_ = episode_seed;
  levels_ = levels;
  step_ = 0;
  episode_return_ = 0.0;
  Rng spawn = SpawnRng(episode_seed);
  SpawnEpisode(c, levels, spawn, target_, agents_.data(), dynamics_.data());
  prev_action_ = {};
  lost_s_ = {};
  occlusion_ = {};
  pose_noise_ = {};
  track_.Reset();
  const double delay = Level(levels, CurriculumDim::kCommDelay);
  const double drop = Level(levels, CurriculumDim::kCommDropout);
  auto reset = [&](RecordStream& s, int src, int dst) {
    s.Reset(StreamSeed(episode_seed, src, dst));
    s.SetDelayScale(delay);
    s.SetDropScale(drop);
  };
  for (int src = 0; src < n; ++src) {
    for (int dst = 0; dst < n; ++dst) reset(links_[src * n + dst], src, dst);
    reset(to_estimator_[src], src, n);
  }
  Perceive();
  accumulator_ = estimator::EpisodeAccumulator{};
}

void World::Perceive() {
  const EnvConfig& c = *config_;
  const int n = c.num_agents;
  const double t = time_s();
  const Eigen::Vector3d p_T = target_.state().p_W;
  InlineVector<RecordPair, agents::kMaxAgents> ego, link(static_cast<std::size_t>(n));
  std::array<bool, agents::kMaxAgents> link_made{};
  for (int i = 0; i < n; ++i) {
    const Perception p =
        PerceiveAgent(c, levels_, agents_[i], p_T, episode_seed_, i, step_, occlusion_[i]);
    detection_[i] = p.detection;
    const agents::AgentRecord noisy =
        NoisyRecord(c, levels_, p.clean, episode_seed_, i, step_, pose_noise_[i]);
    ego.push_back(EgoPair(p.clean, noisy));
  }
  // A link's pair (the noisy record's wire form) is made once, on the first link that transmits.
  auto link_of = [&](int src) -> const RecordPair& {
    if (!link_made[src]) {
      link[src] = LinkPair(ego[src].clean, ego[src].noisy);
      link_made[src] = true;
    }
    return link[src];
  };

  // Offer then release on every stream at the step's time.
  for (int src = 0; src < n; ++src) {
    auto make_link = [&] { return link_of(src); };
    for (int dst = 0; dst < n; ++dst) {
      RecordStream& s = links_[src * n + dst];
      if (src == dst)
        OfferRecord(s, step_, t, t, ego[src], ego[src]);
      else
        OfferRecordLazily(s, step_, t, t, make_link);
      s.Advance(t);
    }
    OfferRecordLazily(to_estimator_[src], step_, t, t, make_link);
    to_estimator_[src].Advance(t);
  }

  const bool privileged = PrivilegedReward(c);
  InlineVector<agents::HeldRecord, agents::kMaxAgents> noisy_in(static_cast<std::size_t>(n)),
      clean_in(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int src = 0; src < n; ++src) {
      const RecordStream& s = links_[src * n + i];
      noisy_in[src] = {s.held().noisy, s.has_data(), s.Aoi(t)};
      clean_in[src] = {s.held().clean, s.has_data(), s.Aoi(t)};
    }
    const agents::Action& prev = prev_action_[i];
    AssembleView(c, i, noisy_in[i], noisy_in.data(), prev, view_[i]);
    // track_ is still the step before's: the estimator tracks after the agents have perceived.
    if (c.observation.use_track) view_[i].track = TrackForView(c, track_.estimate, step_ - 1, step_);
    AssembleView(c, i, clean_in[i], clean_in.data(), prev, clean_view_[i], privileged);
  }

  for (int src = 0; src < n; ++src) {
    const RecordStream& s = to_estimator_[src];
    estimator_held_[src] = {s.held().noisy, s.has_data(), s.Aoi(t)};
  }
  score_ = ScoreHeld(c, estimator_held_.data());
}

void World::Step(const float* actions, float* rewards) {
  const EnvConfig& c = *config_;
  const int n = c.num_agents;
  // Sized by the team: a full team's arrays would be written every step.
  InlineVector<agents::Action, agents::kMaxAgents> act(static_cast<std::size_t>(n)),
      before(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < agents::kActionDim; ++k) act[i][k] = actions[i * agents::kActionDim + k];
    agents::SanitizeAction(act[i]);  // non-finite components become 0
    agents::Step(agents_[i], act[i], dynamics_[i], c.dt_s);
  }
  target_.Step(c.dt_s);
  ++step_;
  // The view of step k carries the action just taken (a_{k-1}) as its previous action.
  for (int i = 0; i < n; ++i) {
    before[i] = prev_action_[i];
    prev_action_[i] = act[i];
  }
  Perceive();

  std::array<Eigen::Vector3d, agents::kMaxAgents> p;
  std::array<bool, agents::kMaxAgents> valid{};
  double dist_sum = 0.0;
  const Eigen::Vector3d p_T = target_.state().p_W;
  for (int i = 0; i < n; ++i) {
    p[i] = agents_[i].p_W;
    valid[i] = detection_[i].valid;
    dist_sum += (p[i] - p_T).norm();
  }
  const StepOutcome o = EvaluateStep(c, p.data(), valid.data(), step_, lost_s_);

  double reward_mean = 0.0;
  for (int i = 0; i < n; ++i) {
    const double r =
        AgentReward(c, levels_, view_[i], clean_view_[i], o.close[i], act[i], before[i], o.failed());
    rewards[i] = static_cast<float>(r);
    reward_mean += r / n;
  }
  episode_return_ += reward_mean;

  StepMetrics& m = last_step_;
  m.step = step_;
  ScoreStep(score_, p_T, m);
  m.collisions = o.collisions;
  m.mean_target_distance_m = dist_sum / n;
  m.end = o.end();
  // The estimator scores from step 1 on (datri-estimator too), so the track starts there.
  TrackScore ts;
  if (tracking()) {
    TrackHeld(c, estimator_held_.data(), time_s(), score_, track_);
    ts = ScoreTrack(track_.estimate, p_T);
  }
  m.track_valid = ts.valid;
  m.track_error_m = ts.error_m;
  m.track_nees = ts.nees;
  accumulator_.Add(m.tri_valid, m.visible, m.error_m, o.collisions);
  if (m.stale) accumulator_.AddStale();
  accumulator_.AddTrack(ts.valid, m.tri_valid, ts.error_m, ts.nees, kNees95Dof3);
  if (m.end != EndReason::kNone) last_episode_ = accumulator_.EndEpisode();
}

void World::Save(StateWriter& out) const {
  out.Put(episode_seed_);
  out.Put(levels_);
  out.Put(step_);
  out.Put(agents_);
  out.Put(dynamics_);
  out.Put(prev_action_);
  out.Put(detection_);
  out.Put(lost_s_);
  out.Put(target_);
  out.PutVector(links_);
  out.PutVector(to_estimator_);
  out.PutVector(view_);
  out.PutVector(clean_view_);
  out.Put(estimator_held_);
  out.Put(score_);
  out.Put(track_);
  out.Put(accumulator_);
  out.Put(last_episode_);
  out.Put(last_step_);
  out.Put(episode_return_);
}

bool World::Load(StateReader& in) {
  return in.Get(episode_seed_) && in.Get(levels_) && in.Get(step_) && in.Get(agents_) &&
         in.Get(dynamics_) && in.Get(prev_action_) && in.Get(detection_) && in.Get(lost_s_) &&
         in.Get(target_) && in.GetVector(links_) && in.GetVector(to_estimator_) &&
         in.GetVector(view_) && in.GetVector(clean_view_) && in.Get(estimator_held_) && in.Get(score_) && in.Get(track_) &&
         in.Get(accumulator_) && in.Get(last_episode_) && in.Get(last_step_) &&
         in.Get(episode_return_);
}

TraceRow MakeTraceRow(const World& w, int episode, const float* rewards) {
  TraceRow r;
  r.episode = episode;
  r.step = w.step();
  r.t_s = w.time_s();
  r.p_WT = w.target().p_W;
  for (int i = 0; i < w.num_agents(); ++i) {
    r.p_agents[i] = w.agent(i).p_W;
    r.det_valid[i] = w.detections()[i].valid;
    r.det_u[i] = w.detections()[i].u;
    r.det_v[i] = w.detections()[i].v;
    r.est_aoi_ns[i] = AoiNs(w.estimator_held(i));
    if (rewards) r.reward[i] = rewards[i];
  }
  const estimator::TriangulationResult& e = w.estimator_score().estimate;
  r.est_valid = w.estimator_score().Usable();
  r.p_est = e.p_WT;
  r.est_sqrt_trace_m = e.sqrt_trace;
  r.est_error_m = w.last_step().error_m;
  const estimator::TrackEstimate& t = w.track().estimate;
  r.track_valid = t.valid;
  r.p_track = t.p_W;
  r.v_track = t.v_W;
  r.track_sqrt_trace_m = std::sqrt(std::max(0.0, t.cov(0, 0) + t.cov(1, 1) + t.cov(2, 2)));
  r.track_error_m = w.last_step().track_error_m;
  r.has_reward = rewards != nullptr;
  r.terminated = w.step() > 0 && w.last_step().end != EndReason::kNone &&
                 w.last_step().end != EndReason::kTruncated;
  r.truncated = w.step() > 0 && w.last_step().end == EndReason::kTruncated;
  return r;
}

}  // namespace datri::world
