#include "estimator/node/estimator_node.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "agents/core/base/atomic_file.h"
#include "agents/core/base/build_info.h"
#include "agents/core/base/config_error.h"
#include "agents/core/observation.h"
#include "agents/world/perception.h"
#include "agents/world/scoring.h"
#include "agents/world/step_rules.h"
#include "estimator/core/metrics_json.h"
#include "estimator/core/triangulation.h"

namespace datri::estimator {

using Clock = std::chrono::steady_clock;
using world::CurriculumDim;

EstimatorNode::EstimatorNode(const runtime::Scenario& scenario, bus::Bus& bus)
    : sc_(scenario),
      n_(scenario.env.num_agents),
      episode_sub_(bus.Subscriber<bus::Episode>(bus::kTopicEpisode)),
      target_sub_(bus.Subscriber<bus::TargetState>(bus::kTopicTargetState)),
      state_sub_(bus.Subscriber<bus::AgentState>(bus::kTopicAgentState)),
      estimate_pub_(bus.Publisher<bus::TargetEstimate>(bus::kTopicTargetEstimate)),
      track_pub_(bus.Publisher<bus::TargetTrack>(bus::kTopicTargetTrack)),
      track_(scenario.env),
      episode_gate_(scenario) {
  if (sc_.system.lockstep) step_done_sub_.emplace(bus.Subscriber<bus::StepDone>(bus::kTopicStepDone));
  if (sc_.system.network == runtime::Network::kEmulated) {
    const std::string own =
        bus::LinkPartition(static_cast<std::uint32_t>(scenario.system.estimator_id));
    link_state_sub_.emplace(bus.Subscriber<bus::LinkAgentState>(bus::kTopicLinkAgentState, own));
    link_det_sub_.emplace(bus.Subscriber<bus::LinkDetection>(bus::kTopicLinkDetection, own));
  } else {
    det_sub_.emplace(bus.Subscriber<bus::Detection>(bus::kTopicDetection));
  }
}

void EstimatorNode::StartEpisode(const bus::Episode& ep) {
  episode_ = ep;
  in_episode_ = true;
  held_ = {};
  pairing_.Clear();
  announced_.clear();
  arrived_.clear();
  truth_.clear();
  next_step_ = 1;
  acc_ = EpisodeAccumulator{};
  track_.Reset();
}

void EstimatorNode::Reject(runtime::RejectReason why) {
  ++rejected_;
  rejected_by_.Add(why);
}

void EstimatorNode::Resume() {
  const std::filesystem::path path = std::filesystem::path(sc_.system.output) / "metrics.json";
  if (!std::filesystem::exists(path)) {
    spdlog::info("estimator: --resume, but no {} yet; starting fresh", path.string());
    return;
  }
  nlohmann::json j;
  try {
    std::ifstream in(path);
    j = nlohmann::json::parse(in);
    for (const auto& row : j.at("episodes")) {
      agg_.Add(EpisodeFromJson(row));
      episode_ids_.push_back(row.at("episode_id").get<std::uint32_t>());
    }
    restarts_ = j.value("restarts", 0) + 1;
  } catch (const std::exception& e) {
    throw std::runtime_error("--resume: cannot continue " + path.string() + ": " + e.what());
  }
  if (!episode_ids_.empty()) episodes_done_ = static_cast<int>(episode_ids_.back()) + 1;
  spdlog::info("estimator: resumed {} with {} finished episodes (restart {})", path.string(),
               episode_ids_.size(), restarts_);
}

bool EstimatorNode::JoinedLate(const bus::Episode& ep) {
  // On the wall clock an episode that began well before this process did (a restart; Episode
  // is transient-local) would be scored from whatever is left of it: a phantom episode. The
  // next one is scored whole.
  if (late_skipped_.count(ep.episode_id) > 0) return true;
  if (!runtime::JoinedUnderWay(sc_, ep, started_ns_)) return false;
  late_skipped_.insert(ep.episode_id);
  spdlog::warn("estimator: joined episode {} {:.1f} s after its start; it is not scored",
               ep.episode_id, (started_ns_ - ep.start_time_ns) * 1e-9);
  return true;
}

void EstimatorNode::TakeInputs() {
  const std::uint32_t ep = episode_.episode_id;
  const std::int64_t now_ns = runtime::WallNowNs();
  // A malformed input is counted in any episode; a well-formed one of an episode that is neither
  // the current one nor a neighbour (in flight across the boundary) too.
  auto bad = [&](std::uint32_t episode, runtime::RejectReason why) {
    if (why != runtime::RejectReason::kNone)
      Reject(why);
    else if (in_episode_ && episode + 1 != ep && episode != ep && episode != ep + 1)
      Reject(runtime::RejectReason::kOtherEpisode);
  };
  // Why a sample sent by `agent` is malformed (kNone: well formed).
  auto malformed = [&](std::uint32_t agent, const auto& m) {
    if (agent >= static_cast<std::uint32_t>(n_)) return runtime::RejectReason::kBadId;
    return runtime::Inspect(sc_, m, now_ns);
  };
  std::vector<bus::TargetState> truth = target_sub_.Take();
  SortEarly(truth, early_truth_, [](const bus::TargetState& m) { return m.episode_id; });
  for (const auto& t : truth) {
    const runtime::RejectReason why = runtime::Inspect(sc_, t, now_ns);
    if (why != runtime::RejectReason::kNone || !in_episode_ || t.episode_id != ep) {
      bad(t.episode_id, why);
      continue;
    }
    if (t.step < next_step_ || t.step > episode_.steps) continue;
    StepTruth& s = truth_[t.step];
    s.has_target = true;
    s.p_T = {t.p_W[0], t.p_W[1], t.p_W[2]};
  }
  const bool direct = det_sub_.has_value();
  std::vector<bus::AgentState> states = state_sub_.Take();
  SortEarly(states, early_states_, [](const bus::AgentState& m) { return m.episode_id; });
  for (const auto& a : states) {
    const runtime::RejectReason why = malformed(a.agent_id, a);
    if (why != runtime::RejectReason::kNone || !in_episode_ || a.episode_id != ep) {
      bad(a.episode_id, why);
      continue;
    }
    if (direct) pairing_.Add(a);
    if (a.step < next_step_ || a.step > episode_.steps) continue;
    StepTruth& s = truth_[a.step];
    if (s.have.empty()) {
      s.have.assign(n_, false);
      s.p.assign(n_, Eigen::Vector3d::Zero());
    }
    s.have[a.agent_id] = true;
    s.p[a.agent_id] = {a.p_W[0], a.p_W[1], a.p_W[2]};
  }
  if (direct) {
    std::vector<bus::Detection> dets = det_sub_->Take();
    SortEarly(dets, early_dets_, [](const bus::Detection& m) { return m.episode_id; });
    for (const auto& d : dets) {
      const runtime::RejectReason why = malformed(d.agent_id, d);
      if (why != runtime::RejectReason::kNone || !in_episode_ || d.episode_id != ep) {
        bad(d.episode_id, why);
        continue;
      }
      pairing_.Add(d);
    }
  } else {
    const auto me = static_cast<std::uint32_t>(sc_.system.estimator_id);
    auto count = [&](std::int64_t release_ns, int topic) {
      if (!sc_.system.lockstep) return;
      ++arrived_[runtime::StepOfStamp(sc_.env, release_ns)][static_cast<std::size_t>(topic)];
    };
    std::vector<bus::LinkAgentState> ls = link_state_sub_->Take();
    SortEarly(ls, early_link_states_, [](const bus::LinkAgentState& m) { return m.state.episode_id; });
    for (const auto& l : ls) {
      if (l.dst_id != me) continue;
      const runtime::RejectReason why = l.src_id != l.state.agent_id ? runtime::RejectReason::kBadId
                                                                     : malformed(l.src_id, l.state);
      if (why != runtime::RejectReason::kNone || !in_episode_ || l.state.episode_id != ep) {
        bad(l.state.episode_id, why);
        continue;
      }
      count(l.release_time_ns, 0);
      pairing_.Add(l.state);
    }
    std::vector<bus::LinkDetection> ld = link_det_sub_->Take();
    SortEarly(ld, early_link_dets_, [](const bus::LinkDetection& m) { return m.detection.episode_id; });
    for (const auto& l : ld) {
      if (l.dst_id != me) continue;
      const runtime::RejectReason why = l.src_id != l.detection.agent_id
                                            ? runtime::RejectReason::kBadId
                                            : malformed(l.src_id, l.detection);
      if (why != runtime::RejectReason::kNone || !in_episode_ || l.detection.episode_id != ep) {
        bad(l.detection.episode_id, why);
        continue;
      }
      count(l.release_time_ns, 1);
      pairing_.Add(l.detection);
    }
  }
  if (step_done_sub_) {
    std::vector<bus::StepDone> done = step_done_sub_->Take();
    SortEarly(done, early_done_, [](const bus::StepDone& m) { return m.episode_id; });
    for (const auto& m : done)
      if (m.dst_id == static_cast<std::uint32_t>(sc_.system.estimator_id) && in_episode_ &&
          m.episode_id == ep)
        announced_[m.step] = m.released;
  }
  pairing_.Drain([&](const bus::AgentState& s, const bus::Detection& d) { Accept(s, d); });
}

void EstimatorNode::Accept(const bus::AgentState& s, const bus::Detection& d) {
  agents::AgentRecord r = runtime::RecordFromMessages(s, d);
  // Direct: the raw record is the clean path; the estimator holds its noisy path, the world's.
  if (det_sub_.has_value())
    r = world::NoisyRecord(sc_.env, runtime::PinnedLevels(episode_.curriculum_level), r,
                           episode_.seed, static_cast<int>(s.agent_id), static_cast<int>(s.step),
                           pose_noise_[s.agent_id]);
  Held& h = held_[s.agent_id];
  const std::int64_t gen = runtime::HeldStamp(sc_, s.header.gen_time_ns, runtime::WallNowNs());
  if (!h.has || gen >= h.gen_ns) h = {r, true, gen, s.step};
}

bool EstimatorNode::LockstepComplete(std::uint32_t step) const {
  const auto a = announced_.find(step);
  if (a == announced_.end()) return false;
  const auto r = arrived_.find(step);
  const std::array<std::uint32_t, 2> none{};
  for (std::uint32_t c : r == arrived_.end() ? none : r->second)
    if (c != a->second) return false;
  return true;
}

void EstimatorNode::Score(std::uint32_t step, StepTruth& s) {
  const std::int64_t now = runtime::WallNowNs();
  const runtime::SimClock clock{episode_.start_time_ns, sc_.system.time_scale};
  std::array<agents::HeldRecord, agents::kMaxAgents> held{};
  bus::TargetEstimate est;
  est.aoi_ns.assign(static_cast<std::size_t>(n_), 0);
  for (int i = 0; i < n_; ++i) {
    const Held& h = held_[i];
    held[i] = {h.rec, h.has, h.has ? runtime::HeldAoiS(sc_, clock, step, now, h.gen_ns, h.gen_step) : 0.0};
    // Wall ns on the wall clock; in lockstep the simulated ns the world reports.
    est.aoi_ns[i] = sc_.system.lockstep ? world::AoiNs(held[i]) : h.has ? now - h.gen_ns : -1;
  }
  for (int i = 0; i < n_; ++i)
    if (held[i].has_data) aoi_hist_.Add(held[i].aoi_s);
  const world::EstimatorScore score = world::ScoreHeld(sc_.env, held.data());
  world::StepMetrics m;
  ScoreStep(score, s.p_T, m);
  std::array<Eigen::Vector3d, agents::kMaxAgents> p;
  std::array<bool, agents::kMaxAgents> present{};
  for (int i = 0; i < n_ && !s.have.empty(); ++i) {
    p[i] = s.p[i];
    present[i] = s.have[i];
  }
  const int collisions = world::CountCollisions(sc_.env, p.data(), present.data());
  acc_.Add(m.tri_valid, m.visible, m.error_m, collisions);
  if (m.stale) acc_.AddStale();
  world::TrackHeld(sc_.env, held.data(), world::StepTimeS(sc_.env, static_cast<int>(step)), score,
                   track_);
  const world::TrackScore ts = world::ScoreTrack(track_.estimate, s.p_T);
  acc_.AddTrack(ts.valid, m.tri_valid, ts.error_m, ts.nees, world::kNees95Dof3);
  PublishTrack(step);
  const estimator::TriangulationResult& r = score.estimate;
  est.header = {static_cast<std::uint32_t>(sc_.system.estimator_id), seq_++,
                runtime::StampNs(sc_, step)};
  est.episode_id = episode_.episode_id;
  est.step = step;
  est.valid = r.valid;
  est.reason = static_cast<std::uint8_t>(r.valid ? bus::EstimateReason::kValid
                                          : score.detections < 2 ? bus::EstimateReason::kTooFewRays
                                                                 : bus::EstimateReason::kUncertaintyTooHigh);
  for (int c = 0; c < 3; ++c) est.p_W[c] = r.p_WT[c];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) est.cov[a * 3 + b] = r.cov(a, b);
  est.sqrt_trace = r.valid ? r.sqrt_trace : 0.0;
  est.max_aoi_ns = score.detections > 0 ? std::llround(score.max_aoi_s * 1e9) : -1;
  est.stale = r.valid && score.stale;
  estimate_pub_.Publish(est);
}

void EstimatorNode::PublishTrack(std::uint32_t step) {
  const TrackEstimate& t = track_.estimate;
  bus::TargetTrack m;
  m.header = {static_cast<std::uint32_t>(sc_.system.estimator_id), track_seq_++,
              runtime::StampNs(sc_, step)};
  m.episode_id = episode_.episode_id;
  m.step = step;
  m.valid = t.valid;
  for (int c = 0; c < 3; ++c) {
    m.p_W[c] = t.p_W[c];
    m.v_W[c] = t.v_W[c];
  }
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) m.cov[a * 6 + b] = t.cov(a, b);
  m.newest_age_ns = t.valid ? world::TrackAgeToWireNs(t.newest_age_s) : -1;
  m.applied = static_cast<std::uint64_t>(t.applied);
  track_pub_.Publish(m);
}

void EstimatorNode::ScoreReady(bool force_all, std::uint32_t up_to) {
  while (next_step_ <= up_to) {
    auto it = truth_.find(next_step_);
    bool ready = it != truth_.end() && it->second.has_target;
    bool lost_truth = false;
    if (sc_.system.lockstep && !force_all) {
      bool all = ready && !it->second.have.empty();
      for (bool h : all ? it->second.have : std::vector<bool>{}) all = all && h;
      if (!all || !LockstepComplete(next_step_)) return;
    } else if (!force_all) {
      // Best-effort truth can be lost: a step whose agent truth is incomplete is scored once
      // later steps are in, and a step whose TargetState never came is then passed over
      // (counted), instead of holding back every later step of the episode.
      const auto later = truth_.find(next_step_ + 3);
      const bool later_in = later != truth_.end() && later->second.has_target;
      if (ready) {
        bool all = !it->second.have.empty();
        for (bool h : it->second.have) all = all && h;
        ready = all || later_in;
      } else {
        lost_truth = later_in;
      }
    }
    if (!ready && !lost_truth && !force_all) return;
    if (it != truth_.end() && it->second.has_target) {
      Score(next_step_, it->second);
    } else {
      ++rejected_;  // the step's truth never came: scored as invalid
      acc_.Add(false, false, 0.0, 0);
    }
    if (it != truth_.end()) truth_.erase(it);
    ++next_step_;
  }
}

void EstimatorNode::FinishEpisode(std::uint32_t steps) {
  auto take = [&] {
    TakeInputs();
    ScoreReady(false, steps);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  };
  if (sc_.system.lockstep) {
    // Every step of a step-locked episode is scored from its complete inputs.
    runtime::WaitLockstep(sc_, [&] { return next_step_ > steps; }, take,
                          "the last steps' records of episode " +
                              std::to_string(episode_.episode_id));
  } else {
    const auto until = Clock::now() + std::chrono::milliseconds(300);
    while (Clock::now() < until && next_step_ <= steps) take();
  }
  ScoreReady(true, steps);
  const EpisodeMetrics m = acc_.EndEpisode();
  agg_.Add(m);
  episode_ids_.push_back(episode_.episode_id);
  spdlog::info(
      "estimator: episode {} steps {} rmse {:.3f} m valid {:.1f}% visible {:.1f}% track rmse "
      "{:.3f} m ({:.1f}% of steps)",
      episode_.episode_id, m.steps, m.rmse_m, m.tri_valid_pct, m.visibility_pct, m.track_rmse_m,
      m.track_valid_pct);
  in_episode_ = false;
  next_episode_id_ = episode_.episode_id + 1;
  // After every episode, so that a crash loses at most the episode under way.
  WriteMetrics();
}

std::map<std::string, std::uint64_t> EstimatorNode::RejectedByReason() const {
  // ScoreReady counts in rejected_ alone the steps whose truth never came.
  std::map<std::string, std::uint64_t> m = rejected_by_.ByName();
  if (rejected_ > rejected_by_.total()) m["missing_truth"] = rejected_ - rejected_by_.total();
  return m;
}

void EstimatorNode::WriteMetrics() const {
  nlohmann::json j;
  j["episodes"] = nlohmann::json::array();
  for (std::size_t e = 0; e < agg_.episodes().size(); ++e) {
    nlohmann::json row = EpisodeJson(agg_.episodes()[e]);
    row["episode_id"] = episode_ids_[e];
    j["episodes"].push_back(std::move(row));
  }
  j["aggregate"] = AggregateJson(agg_.Summarize(kSummaryLoPct, kSummaryHiPct));
  AddBuildInfo(j);
  // Simulated ms (wall ms times system.time_scale off lockstep), as the world's AoI.
  j["estimator_aoi_ms"] = {{"n", aoi_hist_.count()},
                           {"p50", aoi_hist_.PercentileMs(50)},
                           {"p95", aoi_hist_.PercentileMs(95)},
                           {"p99", aoi_hist_.PercentileMs(99)},
                           {"max", aoi_hist_.max_ms()}};
  j["restarts"] = restarts_;
  j["rejected_inputs"] = rejected_;
  j["rejected_inputs_by_reason"] = RejectedByReason();
  j["env"] = world::SummarizeEnvConfig(sc_.env);
  WriteFileAtomically(std::filesystem::path(sc_.system.output) / "metrics.json", j.dump(2) + "\n");
}

int EstimatorNode::Run() {
  if (sc_.system.lockstep) {
    // The target waits for every estimate (and datri-launch traces them): a reliable sample
    // published before its reader matched would never reach it.
    const auto deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s * 3);
    while (Clock::now() < deadline && !runtime::StopRequested() &&
           estimate_pub_.MatchedSubscribers() < 2)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  auto idle_deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s * 6 + 30);
  int code = 130;
  while (!runtime::StopRequested()) {
    bool done = false;
    for (const auto& ep : episode_sub_.Take()) {
      if (const auto why = episode_gate_.Check(ep, runtime::WallNowNs());
          why != runtime::RejectReason::kNone) {
        Reject(why);
        if (rejected_by_[why] <= 3)
          spdlog::warn("estimator: Episode message refused ({}): episode {} phase {} from node {}",
                       runtime::RejectReasonName(why), ep.episode_id, ep.phase,
                       ep.header.source_id);
        continue;
      }
      if (ep.phase == static_cast<std::uint8_t>(bus::EpisodePhase::kStart)) {
        if ((in_episode_ && ep.episode_id == episode_.episode_id) ||
            static_cast<int>(ep.episode_id) < episodes_done_)
          continue;
        if (JoinedLate(ep)) continue;
        StartEpisode(ep);
      } else if (in_episode_ && ep.episode_id == episode_.episode_id) {
        FinishEpisode(ep.steps);
        episodes_done_ = static_cast<int>(ep.episode_id) + 1;
        done = episodes_done_ >= sc_.system.episodes;
      } else if (!in_episode_ && late_skipped_.count(ep.episode_id) > 0) {
        // The end of the episode it joined late: the run may end with it.
        episodes_done_ = std::max(episodes_done_, static_cast<int>(ep.episode_id) + 1);
        done = episodes_done_ >= sc_.system.episodes;
      }
      idle_deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s * 6 + 30);
    }
    if (done) {
      code = 0;
      break;
    }
    if (Clock::now() > idle_deadline) {
      spdlog::error("estimator: no episode activity for too long; is datri-target running?");
      code = 1;
      break;
    }
    if (in_episode_) {
      TakeInputs();
      const auto step_before = next_step_;
      ScoreReady(false, episode_.steps);
      // A slow lockstep episode (a large team on few cores) is activity too, not only its start.
      if (next_step_ != step_before)
        idle_deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s * 6 + 30);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  WriteMetrics();
  // Lockstep: let the last reliable estimates reach their readers before the writer goes.
  if (sc_.system.lockstep) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  if (rejected_ > 0)
    spdlog::warn("estimator: {} inputs rejected ({})", rejected_,
                 nlohmann::json(RejectedByReason()).dump());
  return code;
}

}  // namespace datri::estimator
