#include "target/node/target_node.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "agents/core/base/atomic_file.h"

#include "agents/core/observation.h"

namespace datri::target {

using Clock = std::chrono::steady_clock;

TargetNode::TargetNode(const runtime::Scenario& scenario, bus::Bus& bus)
    : sc_(scenario),
      episode_pub_(bus.Publisher<bus::Episode>(bus::kTopicEpisode)),
      state_pub_(bus.Publisher<bus::TargetState>(bus::kTopicTargetState)),
      agent_sub_(bus.Subscriber<bus::AgentState>(bus::kTopicAgentState)),
      det_sub_(bus.Subscriber<bus::Detection>(bus::kTopicDetection)),
      stats_sub_(bus.Subscriber<bus::ChannelStats>(bus::kTopicChannelStats)) {
  if (sc_.system.lockstep) {
    estimate_sub_.emplace(bus.Subscriber<bus::TargetEstimate>(bus::kTopicTargetEstimate));
    observer_sub_.emplace(bus.Subscriber<bus::ObserverReady>(bus::kTopicObserverReady));
  }
  if (sc_.system.online_training)
    weights_sub_.emplace(bus.Subscriber<bus::PolicyWeights>(bus::kTopicPolicyWeights));
}

std::uint32_t TargetNode::Poll(std::uint32_t episode) {
  const int n = sc_.env.num_agents;
  auto slot = [&](std::uint32_t step) -> StepTruth& {
    StepTruth& s = steps_[step];
    if (s.have.empty()) {
      s.have.assign(n, 0);
      s.p.assign(n, Eigen::Vector3d::Zero());
      s.det.assign(n, false);
    }
    return s;
  };
  const std::int64_t now_ns = runtime::WallNowNs();
  // True when a sample of `agent` is taken; a refused one is counted, unless it is a well-formed
  // one of the previous episode (late, harmless).
  auto take = [&](std::uint32_t agent, std::uint32_t of_episode, const auto& m) {
    const runtime::RejectReason why = agent >= static_cast<std::uint32_t>(n)
                                          ? runtime::RejectReason::kBadId
                                          : runtime::Inspect(sc_, m, now_ns);
    if (why != runtime::RejectReason::kNone) {
      rejected_.Add(why);
      return false;
    }
    if (of_episode == episode) return true;
    if (of_episode + 1 != episode) rejected_.Add(runtime::RejectReason::kOtherEpisode);
    return false;
  };
  for (const auto& m : agent_sub_.Take()) {
    if (!take(m.agent_id, m.episode_id, m)) continue;
    ready_[m.agent_id] = true;
    if (m.step < next_check_) continue;
    StepTruth& s = slot(m.step);
    s.have[m.agent_id] |= 1;
    s.p[m.agent_id] = {m.p_W[0], m.p_W[1], m.p_W[2]};
  }
  for (const auto& d : det_sub_.Take()) {
    if (!take(d.agent_id, d.episode_id, d)) continue;
    if (d.step < next_check_) continue;
    StepTruth& s = slot(d.step);
    s.have[d.agent_id] |= 2;
    s.det[d.agent_id] = d.valid;
  }
  if (estimate_sub_)
    for (const auto& e : estimate_sub_->Take()) {
      if (!runtime::PlausibleStamp(sc_, e.header.gen_time_ns, now_ns)) {
        rejected_.Add(runtime::RejectReason::kFutureStamp);
        continue;
      }
      if (e.episode_id == episode) estimated_ = std::max<std::int64_t>(estimated_, e.step);
    }
  while (true) {
    auto it = steps_.find(next_check_);
    if (it == steps_.end()) return 0;
    const StepTruth& s = it->second;
    for (int h : s.have)
      if (h != 3) return 0;
    std::array<Eigen::Vector3d, agents::kMaxAgents> p;
    std::array<bool, agents::kMaxAgents> valid{};
    for (int i = 0; i < n; ++i) {
      p[i] = s.p[i];
      valid[i] = s.det[i];
    }
    const std::uint32_t step = next_check_;
    const world::StepOutcome o =
        world::EvaluateStep(sc_.env, p.data(), valid.data(), static_cast<int>(step), lost_s_);
    steps_.erase(it);
    ++next_check_;
    if (o.failed()) return step;
  }
}

std::uint32_t TargetNode::WaitStep(std::uint32_t episode, std::uint32_t k) {
  std::uint32_t fail = 0;
  runtime::WaitLockstep(
      sc_,
      [&] {
        fail = fail ? fail : Poll(episode);
        return fail > 0 || (next_check_ > k && estimated_ >= static_cast<std::int64_t>(k));
      },
      [&] { agent_sub_.WaitFor(std::chrono::microseconds(200)); },
      "the agents and the estimator at step " + std::to_string(k));
  return fail;
}

bool TargetNode::WaitReady(std::uint32_t episode, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < deadline && !runtime::StopRequested()) {
    Poll(episode);
    bool all = true;
    for (bool r : ready_) all = all && r;
    if (all) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

void TargetNode::WriteProgress(const bus::Episode& ep) const {
  const bool start = ep.phase == static_cast<std::uint8_t>(bus::EpisodePhase::kStart);
  const nlohmann::json j = {{"episode", ep.episode_id},
                            {"phase", start ? "start" : "end"},
                            {"start_time_ns", ep.start_time_ns},
                            {"steps", ep.steps}};
  WriteFileAtomically(std::filesystem::path(sc_.system.output) / "target.json", j.dump() + "\n");
}

void TargetNode::Resume() {
  const std::filesystem::path path = std::filesystem::path(sc_.system.output) / "target.json";
  if (!std::filesystem::exists(path)) {
    spdlog::info("target: --resume, but no {} yet; starting fresh", path.string());
    return;
  }
  std::uint32_t id = 0, steps = 0;
  std::int64_t start_ns = 0;
  bool open = false;
  try {
    std::ifstream in(path);
    const nlohmann::json j = nlohmann::json::parse(in);
    id = j.at("episode").get<std::uint32_t>();
    open = j.at("phase").get<std::string>() == "start";
    start_ns = j.at("start_time_ns").get<std::int64_t>();
    steps = j.at("steps").get<std::uint32_t>();
  } catch (const std::exception& e) {
    throw std::runtime_error("--resume: cannot read " + path.string() + ": " + e.what());
  }
  if (id >= static_cast<std::uint32_t>(sc_.system.episodes))
    throw std::runtime_error("--resume: " + path.string() + " names episode " +
                             std::to_string(id) + ", beyond system.episodes");
  first_episode_ = id + 1;
  if (open) {
    // End it where its clock had got to: the receivers score what they have of it.
    bus::Episode end = runtime::EpisodeStartMsg(sc_, id, runtime::EpisodeSeed(sc_.system.seed, id),
                                                steps, 0, 0.0);
    end.start_time_ns = start_ns;
    end.phase = static_cast<std::uint8_t>(bus::EpisodePhase::kEnd);
    const double elapsed_steps =
        (runtime::WallNowNs() - start_ns) * 1e-9 * sc_.system.time_scale / sc_.env.dt_s;
    end.steps = static_cast<std::uint32_t>(
        std::clamp(std::floor(elapsed_steps), 0.0, static_cast<double>(steps)));
    pending_end_ = end;
  }
  spdlog::info("target: resumed after episode {} ({}); continuing with episode {}", id,
               open ? "left open: it ends now" : "ended", first_episode_);
}

int TargetNode::Run() {
  const int n = sc_.env.num_agents;
  const bool emulated = sc_.system.network == runtime::Network::kEmulated;
  // Discovery: agents and the estimator subscribe to the truth; the channel reports itself.
  {
    const auto deadline = Clock::now() + std::chrono::duration<double>(sc_.system.settle_s * 3);
    bool channel_ok = !emulated;
    // Lockstep: datri-launch reads the truth too (the trace) and says when its readers have
    // matched every writer, so that not even the first step's samples can miss it.
    bool observer_ok = !sc_.system.lockstep;
    // Online training: the trainer publishes its starting weights once its transition reader
    // exists. Without this wait a trainer slower to start than the rest (libtorch) joins the
    // first episode under way and loses its start.
    bool trainer_ok = !weights_sub_;
    while (Clock::now() < deadline && !runtime::StopRequested()) {
      if (!stats_sub_.Take().empty()) channel_ok = true;
      if (observer_sub_ && !observer_sub_->Take().empty()) observer_ok = true;
      if (weights_sub_)
        for (const auto& w : weights_sub_->Take())
          trainer_ok = trainer_ok || w.header.source_id == runtime::kTrainerNodeId;
      if (state_pub_.MatchedSubscribers() >= n + 1 + (sc_.system.lockstep ? 1 : 0) && channel_ok &&
          observer_ok && trainer_ok)
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (runtime::StopRequested()) return 130;
    spdlog::info("discovery: {} truth subscribers, channel {}", state_pub_.MatchedSubscribers(),
                 channel_ok ? "ready" : "not seen");
    if (!trainer_ok)
      spdlog::warn("online training: no weights from datri-trainer yet (is it running?); the "
                   "first episode starts without it");
    if (!observer_ok)
      spdlog::warn("lockstep: no observer announced itself ready (is datri-launch running?); "
                   "a trace may miss the first steps");
  }
  const double dt = sc_.env.dt_s;
  const bool lockstep = sc_.system.lockstep;
  const auto steps = static_cast<std::uint32_t>(sc_.env.EpisodeSteps());
  const auto step_wall = std::chrono::duration<double>(dt / sc_.system.time_scale);
  std::vector<agents::AgentState> spawn(static_cast<std::size_t>(n));
  std::vector<agents::DynamicsParams> dyn(static_cast<std::size_t>(n));
  if (pending_end_) {
    pending_end_->header = {runtime::kTargetNodeId, seq_++, runtime::WallNowNs()};
    episode_pub_.Publish(*pending_end_);
    WriteProgress(*pending_end_);
    spdlog::info("episode {}/{} ended after {} steps (interrupted by a restart)",
                 pending_end_->episode_id + 1, sc_.system.episodes, pending_end_->steps);
    pending_end_.reset();
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
  }
  for (int e = static_cast<int>(first_episode_); e < sc_.system.episodes; ++e) {
    const auto id = static_cast<std::uint32_t>(e);
    TargetMotion motion(sc_.env.target);
    const std::uint64_t seed = runtime::EpisodeSeed(sc_.system.seed, id);
    runtime::SpawnFromSeed(sc_.env, seed, sc_.system.curriculum_level, motion, spawn.data(), dyn.data());
    steps_.clear();
    next_check_ = 1;
    lost_s_ = {};
    estimated_ = -1;
    ready_.assign(n, false);

    bus::Episode ep = runtime::EpisodeStartMsg(sc_, id, seed, steps, seq_++, 0.3);
    if (lockstep) ep.header.gen_time_ns = ep.start_time_ns = 0;  // simulated time from step 0
    episode_pub_.Publish(ep);
    if (!WaitReady(id, sc_.system.settle_s))
      spdlog::warn("episode {}: not every agent reported ready within {} s", id, sc_.system.settle_s);
    if (!lockstep && runtime::WallNowNs() > ep.start_time_ns - static_cast<std::int64_t>(0.05e9)) {
      // Readiness came late: move the start (same episode id, receivers follow it).
      ep.header = {runtime::kTargetNodeId, seq_++, runtime::WallNowNs()};
      ep.start_time_ns = ep.header.gen_time_ns + static_cast<std::int64_t>(0.2e9);
      episode_pub_.Publish(ep);
    }
    WriteProgress(ep);
    spdlog::info("episode {}/{} seed {} starts", id + 1, sc_.system.episodes, seed);
    // Map the wall start onto the steady clock for scheduling.
    const auto start =
        Clock::now() + std::chrono::nanoseconds(lockstep ? 0 : ep.start_time_ns - runtime::WallNowNs());
    std::uint32_t ended = steps;
    for (std::uint32_t k = 0; k <= steps; ++k) {
      if (k > 0) motion.Step(dt);
      if (!lockstep &&
          !runtime::SleepUntil(start + std::chrono::duration_cast<Clock::duration>(step_wall * k)))
        return 130;
      if (runtime::StopRequested()) return 130;
      bus::TargetState ts;
      ts.header = {runtime::kTargetNodeId, seq_++, runtime::StampNs(sc_, k)};
      ts.episode_id = id;
      ts.step = k;
      for (int c = 0; c < 3; ++c) {
        ts.p_W[c] = motion.state().p_W[c];
        ts.v_W[c] = motion.state().v_W[c];
      }
      state_pub_.Publish(ts);
      // Lockstep: step 0 is not scored; step k > 0 completes when it is checked and scored.
      const std::uint32_t fail = !lockstep ? Poll(id) : k > 0 ? WaitStep(id, k) : 0;
      if (fail > 0) {
        ended = fail;
        break;
      }
    }
    // Give the last step's inputs time to arrive, then check them.
    if (ended == steps && !lockstep) {
      const auto until = Clock::now() + std::chrono::milliseconds(100);
      while (Clock::now() < until) {
        const std::uint32_t fail = Poll(id);
        if (fail > 0) {
          ended = fail;
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    }
    bus::Episode end = ep;
    end.header = {runtime::kTargetNodeId, seq_++, runtime::WallNowNs()};
    end.phase = static_cast<std::uint8_t>(bus::EpisodePhase::kEnd);
    end.steps = ended;
    episode_pub_.Publish(end);
    WriteProgress(end);
    spdlog::info("episode {}/{} ended after {} steps{}", id + 1, sc_.system.episodes, ended,
                 ended < steps ? " (terminated)" : "");
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
  }
  if (rejected_.total() > 0)
    spdlog::warn("rejected {} bad input messages ({})", rejected_.total(), rejected_.Summary());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return 0;
}

}  // namespace datri::target
