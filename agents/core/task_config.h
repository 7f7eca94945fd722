// Task-level configuration an agent needs: observation switches (eq. 6, the AoI and stacking
// ablations) and the reward weights of eqs. 15-18. The vectorized simulator and the agent
// process use the same structs, so a policy sees the same observations in both.
#pragma once

#include <array>
#include <string_view>

#include "agents/core/base/config_fields.h"

namespace datri::agents {

struct ObservationConfig {
  bool use_aoi = true;         // include each teammate's AoI (false: the "No AoI" ablation)
  int stack_k = 1;             // frames stacked into one observation, [1, 8]; 1 = no stacking
  int stack_skip = 10;         // steps between stacked frames, [1, 60]
  double aoi_scale_s = 0.5;    // AoI is observed as AoI / aoi_scale_s, clipped at aoi_clip; s, > 0
  double aoi_clip = 10.0;      // upper clip of the normalised AoI, > 0
  double position_scale_m = 100.0;  // positions are observed divided by this, m, > 0
  // Without a triangulation, fill its block with the mean monocular estimate of the held
  // detections (flag 0, uncertainty slot 1) instead of zeros; not in the paper, off by default.
  bool monocular_fallback = false;
  // Add the estimator's target track (TargetTrack of the step before, predicted to this step)
  // to the observation: where the target is now, its velocity, uncertainty and the age of the
  // newest record in it. Beyond the paper; off by default (another policy layout when on).
  bool use_track = false;
  // Add the nearest teammate (by its held record) in the frame a collision is judged in: from
  // C = 3 on, the mate blocks hold each teammate's position on the scale of the scene
  // (position_scale_m), where the 5 m of a collision are a few hundredths. Beyond the paper; off
  // by default (another policy layout when on).
  bool nearest_mate = false;
  double nearest_mate_scale_m = 20.0;  // distances observed as min(d / scale, 1), m, > 0

  bool operator==(const ObservationConfig&) const = default;
};

enum class RewardPath { kPerception, kPrivileged };
constexpr auto EnumNames(RewardPath) {
  return std::to_array<EnumEntry<RewardPath>>(
      {{RewardPath::kPerception, "perception"}, {RewardPath::kPrivileged, "privileged"}});
}

struct RewardConfig {
  // perception: r_tri and r_img from the noisy delayed records the agent observes;
  // privileged: from the clean delayed records (same delays, no noise). Observations never change.
  RewardPath path = RewardPath::kPerception;
  double s_tri = 0.5;          // r_tri = s_tri / sqrt(tr Sigma_X), m, >= 0
  double tri_floor_m = 0.25;   // sqrt(tr Sigma) is floored here so r_tri <= s_tri / floor, m, > 0
  // Precision exponent p (not in the paper; 1 = eq. 15): r_tri = s_tri / max(sqrt(tr Sigma), floor)^p
  // (sqrt(tr Sigma) in metres). p > 1 pays more for a precise estimate relative to a merely valid
  // one: the reward's relative slope is -p / sqrt(tr Sigma).
  double tri_exponent = 1.0;   // [0.25, 4]
  double s_ctr = 0.2;          // centring weight, >= 0
  double lambda_ctr = 2.0;     // centring decay per normalised image unit, > 0
  double s_sz = 0.1;           // box-size weight, >= 0
  double lambda_sz = 1.0;      // size decay per relative area error |A - A_ref| / A_ref, > 0
  double box_ref_px = 24.0;    // reference box side, A_ref = box_ref_px^2 / image area; px, > 0
  double s_coll = 10.0;        // collision penalty weight of eq. 17 (per second in collision), >= 0
  double d_min_m = 5.0;        // collision distance of eq. 17, m, > 0
  double w_action = 0.01;      // action magnitude penalty weight (on mean a^2), >= 0
  double w_jerk = 0.02;        // jerk penalty weight (on mean (a - a_prev)^2), >= 0
  double terminal_penalty = 5.0;  // reward -terminal_penalty on a terminal failure, >= 0
  // Target standoff (not in the paper; 0 = off): r_standoff = -s_standoff dt max(0, 1 - d / d_standoff)
  // with d the range from the agent's own record to the view's triangulated estimate (both from
  // the reward path, so a perception-consistent reward stays perception-consistent). r_tri grows
  // as an agent closes in and nothing else in eqs. 15-18 keeps it off the target itself.
  double s_standoff = 0.0;     // weight, per second at zero range, >= 0
  double d_standoff_m = 20.0;  // range where the penalty starts, m, > 0
  // Look-up limit (not in the paper; 0 = off): r_elevation = -s_elevation dt
  // max(0, (e - e_lim) / (90 deg - e_lim)) with e the elevation of the estimate above the ego
  // record (same records as the standoff). An agent flying under a high target runs its gimbal
  // into the tilt stop and loses the target overhead; nothing else in the reward sees it coming.
  double s_elevation = 0.0;          // weight, per second at 90 deg, >= 0
  double elevation_limit_deg = 50.0; // elevation where the penalty starts, deg, [0, 89]

  bool operator==(const RewardConfig&) const = default;
};

// Field visitors (agents/core/base/config_fields.h). The weights' upper bound 1e6 only catches
// typos.
template <ConfigOf<ObservationConfig> C, class V>
void VisitFields(C& c, V& v) {
  v("use_aoi", c.use_aoi);
  v("stack_k", c.stack_k, Range(1, 8));
  v("stack_skip", c.stack_skip, Range(1, 60));
  v("aoi_scale_s", c.aoi_scale_s, Above(0.0));
  v("aoi_clip", c.aoi_clip, Above(0.0));
  v("position_scale_m", c.position_scale_m, Above(0.0));
  v("monocular_fallback", c.monocular_fallback);
  v("use_track", c.use_track);
  v("nearest_mate", c.nearest_mate);
  v("nearest_mate_scale_m", c.nearest_mate_scale_m, Above(0.0));
}

template <ConfigOf<RewardConfig> C, class V>
void VisitFields(C& c, V& v) {
  v("path", c.path);
  v("s_tri", c.s_tri, Range(0.0, 1e6));
  v("tri_floor_m", c.tri_floor_m, Above(0.0));
  v("tri_exponent", c.tri_exponent, Range(0.25, 4.0));
  v("s_ctr", c.s_ctr, Range(0.0, 1e6));
  v("lambda_ctr", c.lambda_ctr, Above(0.0));
  v("s_sz", c.s_sz, Range(0.0, 1e6));
  v("lambda_sz", c.lambda_sz, Above(0.0));
  v("box_ref_px", c.box_ref_px, Above(0.0));
  v("s_coll", c.s_coll, Range(0.0, 1e6));
  v("d_min_m", c.d_min_m, Above(0.0));
  v("w_action", c.w_action, Range(0.0, 1e6));
  v("w_jerk", c.w_jerk, Range(0.0, 1e6));
  v("terminal_penalty", c.terminal_penalty, Range(0.0, 1e6));
  v("s_standoff", c.s_standoff, Range(0.0, 1e6));
  v("d_standoff_m", c.d_standoff_m, Above(0.0));
  v("s_elevation", c.s_elevation, Range(0.0, 1e6));
  v("elevation_limit_deg", c.elevation_limit_deg, Range(0.0, 89.0));
}

}  // namespace datri::agents
