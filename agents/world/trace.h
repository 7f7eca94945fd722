// The per-step trace of one episode, written identically by datri-eval (from the vectorized
// simulator) and by datri-launch (from the messages of a distributed run): a CSV row per step
// with the truth, every agent's detection, the estimator's held records (their AoI) and its
// estimate, every agent's reward and the done flags. Doubles are printed with 17 significant
// digits, so two traces are equal as text exactly when the runs agree to the last bit.
//
// Columns (C agents): episode, step, t_s, target_x/y/z, for each agent i: agent<i>_x/y/z,
// det<i>_valid, det<i>_u, det<i>_v, est_aoi<i>_ns (-1 without data), est_gen<i>_step (the held
// record's generation step, -30 for a pre-roll record at 1 s before the start with dt = 1/30 s;
// empty without data), then est_valid, est_x/y/z, est_sqrt_trace_m, est_error_m (empty when not
// valid), track_valid, track_x/y/z, track_vx/vy/vz, track_sqrt_trace_m (sqrt of the trace of
// the track's position covariance), track_error_m (empty when no track; tracking.h),
// reward<i> for each agent (the reward of the action taken at step - 1; empty at step 0),
// terminated, truncated.
#pragma once

#include <array>
#include <cstdint>
#include <ostream>

#include <Eigen/Core>

#include "agents/core/observation.h"

namespace datri::world {

struct TraceRow {
  int episode = 0;
  int step = 0;
  double t_s = 0.0;
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, agents::kMaxAgents> p_agents{};
  std::array<bool, agents::kMaxAgents> det_valid{};
  std::array<double, agents::kMaxAgents> det_u{}, det_v{};
  std::array<std::int64_t, agents::kMaxAgents> est_aoi_ns{};  // -1: nothing held
  bool est_valid = false;
  Eigen::Vector3d p_est = Eigen::Vector3d::Zero();
  double est_sqrt_trace_m = 0.0;
  double est_error_m = 0.0;
  bool track_valid = false;
  Eigen::Vector3d p_track = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_track = Eigen::Vector3d::Zero();
  double track_sqrt_trace_m = 0.0;
  double track_error_m = 0.0;
  bool has_reward = false;
  std::array<float, agents::kMaxAgents> reward{};
  bool terminated = false;
  bool truncated = false;
};

void WriteTraceHeader(std::ostream& out, int num_agents);
// dt_s converts the held records' AoI into generation steps.
void WriteTraceRow(std::ostream& out, const TraceRow& row, int num_agents, double dt_s);

}  // namespace datri::world
