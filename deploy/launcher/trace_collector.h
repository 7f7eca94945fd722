// The per-step trace of a distributed run (datri-launch --trace FILE), assembled from the
// messages every process publishes: the truth (TargetState), every agent's state and detection,
// the estimator's TargetEstimate and TargetTrack and every agent's Transition (its reward and done flags). The
// rows are the world's trace rows (agents/world/trace.h), so a lockstep run's file equals
// `datri-eval --trace` of the same episodes.
//
// Topics
//   reads   datri/agent_state, datri/detection, datri/transition, datri/target_track (own
//           subscribers);
//           datri/target_state and datri/target_estimate are handed in by the launcher, which
//           reads them for its progress line too.
//   the launcher publishes datri/lockstep/observer_ready once these readers and its own have
//   matched every writer (launcher.cc)
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <utility>
#include <vector>

#include "agents/world/trace.h"
#include "idl/bus.h"
#include "idl/runtime/scenario.h"

namespace datri::deploy {

class TraceCollector {
 public:
  // max_episodes > 0: only episodes 0 .. max_episodes - 1 are kept (bounded memory).
  TraceCollector(const runtime::Scenario& scenario, bus::Bus& bus, int max_episodes = 0);

  void Take(const std::vector<bus::TargetState>& truth,
            const std::vector<bus::TargetEstimate>& estimates);
  // Rows of every scored step (step >= 1) in (episode, step) order.
  void Write(std::ostream& out) const;
  std::size_t rows() const { return rows_.size(); }
  // Writers of the agent states, detections, transitions and tracks that this collector's
  // readers have matched, and how many there are to match (one of the first three per agent,
  // the estimator's track).
  int WritersMatched() const;
  int WritersExpected() const { return 3 * sc_.env.num_agents + 1; }

 private:
  struct Row {
    world::TraceRow row;
    int parts = 0;  // bit per part received: 1 truth, 2 estimate, 4 << i agent i's state
  };
  Row& At(std::uint32_t episode, std::uint32_t step);
  bool Keeps(std::uint32_t episode) const {
    return max_episodes_ <= 0 || episode < static_cast<std::uint32_t>(max_episodes_);
  }

  const runtime::Scenario& sc_;
  bus::TopicSubscriber<bus::AgentState> state_sub_;
  bus::TopicSubscriber<bus::Detection> det_sub_;
  bus::TopicSubscriber<bus::Transition> transition_sub_;
  bus::TopicSubscriber<bus::TargetTrack> track_sub_;
  int max_episodes_;
  std::map<std::pair<std::uint32_t, std::uint32_t>, Row> rows_;
};

}  // namespace datri::deploy
