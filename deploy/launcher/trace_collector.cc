#include "deploy/launcher/trace_collector.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "agents/world/perception.h"

namespace datri::deploy {

TraceCollector::TraceCollector(const runtime::Scenario& scenario, bus::Bus& bus, int max_episodes)
    : sc_(scenario),
      state_sub_(bus.Subscriber<bus::AgentState>(bus::kTopicAgentState)),
      det_sub_(bus.Subscriber<bus::Detection>(bus::kTopicDetection)),
      transition_sub_(bus.Subscriber<bus::Transition>(bus::kTopicTransition)),
      track_sub_(bus.Subscriber<bus::TargetTrack>(bus::kTopicTargetTrack)),
      max_episodes_(max_episodes) {}

int TraceCollector::WritersMatched() const {
  return state_sub_.MatchedPublishers() + det_sub_.MatchedPublishers() +
         transition_sub_.MatchedPublishers() + track_sub_.MatchedPublishers();
}

TraceCollector::Row& TraceCollector::At(std::uint32_t episode, std::uint32_t step) {
  Row& r = rows_[{episode, step}];
  r.row.episode = static_cast<int>(episode);
  r.row.step = static_cast<int>(step);
  r.row.t_s = world::StepTimeS(sc_.env, static_cast<int>(step));
  return r;
}

void TraceCollector::Take(const std::vector<bus::TargetState>& truth,
                          const std::vector<bus::TargetEstimate>& estimates) {
  const auto n = static_cast<std::uint32_t>(sc_.env.num_agents);
  for (const auto& t : truth) {
    if (t.step == 0 || !Keeps(t.episode_id)) continue;
    Row& r = At(t.episode_id, t.step);
    r.row.p_WT = {t.p_W[0], t.p_W[1], t.p_W[2]};
    r.parts |= 1;
  }
  for (const auto& s : state_sub_.Take()) {
    if (s.step == 0 || s.agent_id >= n || !Keeps(s.episode_id)) continue;
    Row& r = At(s.episode_id, s.step);
    r.row.p_agents[s.agent_id] = {s.p_W[0], s.p_W[1], s.p_W[2]};
    r.parts |= 4 << s.agent_id;
  }
  for (const auto& d : det_sub_.Take()) {
    if (d.step == 0 || d.agent_id >= n || !Keeps(d.episode_id)) continue;
    world::TraceRow& r = At(d.episode_id, d.step).row;
    r.det_valid[d.agent_id] = d.valid;
    r.det_u[d.agent_id] = d.u;
    r.det_v[d.agent_id] = d.v;
  }
  for (const auto& e : estimates) {
    if (e.step == 0 || !Keeps(e.episode_id)) continue;
    Row& r = At(e.episode_id, e.step);
    r.row.est_valid = e.valid && !e.stale;
    r.row.p_est = {e.p_W[0], e.p_W[1], e.p_W[2]};
    r.row.est_sqrt_trace_m = e.sqrt_trace;
    for (std::uint32_t i = 0; i < n; ++i)
      r.row.est_aoi_ns[i] = i < e.aoi_ns.size() ? e.aoi_ns[i] : -1;
    r.parts |= 2;
  }
  for (const auto& t : track_sub_.Take()) {
    if (t.step == 0 || !Keeps(t.episode_id)) continue;
    world::TraceRow& r = At(t.episode_id, t.step).row;
    r.track_valid = t.valid;
    r.p_track = {t.p_W[0], t.p_W[1], t.p_W[2]};
    r.v_track = {t.v_W[0], t.v_W[1], t.v_W[2]};
    r.track_sqrt_trace_m = std::sqrt(std::max(0.0, t.cov[0] + t.cov[7] + t.cov[14]));
  }
  // Transition k - 1 carries the reward and the done flags observed at step k.
  for (const auto& tr : transition_sub_.Take()) {
    if (tr.agent_id >= n || !Keeps(tr.episode_id)) continue;
    world::TraceRow& r = At(tr.episode_id, tr.step + 1).row;
    r.reward[tr.agent_id] = tr.reward;
    r.has_reward = true;
    r.terminated = r.terminated || tr.terminated;
    r.truncated = r.truncated || tr.truncated;
  }
}

void TraceCollector::Write(std::ostream& out) const {
  const int n = sc_.env.num_agents;
  world::WriteTraceHeader(out, n);
  for (const auto& [key, r] : rows_) {
    if ((r.parts & 2) == 0) continue;  // only the steps the estimator scored
    world::TraceRow row = r.row;
    // A position that never arrived (a wall-clock run can lose a sample) is nan, not the
    // origin; in lockstep every part arrives, so the file still equals datri-eval's.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if ((r.parts & 1) == 0) row.p_WT.setConstant(nan);
    for (int i = 0; i < n; ++i)
      if ((r.parts & (4 << i)) == 0) row.p_agents[i].setConstant(nan);
    row.est_error_m = row.est_valid ? (row.p_est - row.p_WT).norm() : 0.0;
    row.track_error_m = row.track_valid ? (row.p_track - row.p_WT).norm() : 0.0;
    world::WriteTraceRow(out, row, n, sc_.env.dt_s);
  }
}

}  // namespace datri::deploy
