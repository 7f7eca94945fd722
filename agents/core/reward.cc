#include "agents/core/reward.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "agents/core/frames.h"

namespace datri::agents {

RewardTerms ComputeReward(const AgentView& view, int close_teammates, const Action& action,
                          const Action& prev_action, const RewardConfig& c,
                          const CameraConfig& camera, double dt, double tri_weight) {
  RewardTerms r;
  if (view.tri.valid) {
    const double sigma = std::max(view.tri.sqrt_trace, c.tri_floor_m);
    // p = 1 divides directly: eq. 15's value to the last bit, whatever pow's rounding.
    r.tri = tri_weight * c.s_tri / (c.tri_exponent == 1.0 ? sigma : std::pow(sigma, c.tri_exponent));
  }
  const AgentRecord& e = view.ego.record;
  if (view.ego.has_data && HasDetection(e)) {
    const double cu = 2.0 * e.u / camera.width_px - 1.0;
    const double cv = 2.0 * e.v / camera.height_px - 1.0;
    const double a = e.box_px * e.box_px;
    const double a_ref = c.box_ref_px * c.box_ref_px;
    r.img = c.s_ctr * std::exp(-c.lambda_ctr * std::hypot(cu, cv)) +
            c.s_sz * std::exp(-c.lambda_sz * std::abs(a - a_ref) / a_ref);
  }
  r.coll = -c.s_coll * dt * close_teammates;
  double mag = 0.0, jerk = 0.0;
  for (std::size_t k = 0; k < kActionDim; ++k) {
    mag += action[k] * action[k];
    const double d = action[k] - prev_action[k];
    jerk += d * d;
  }
  r.act = -(c.w_action * mag + c.w_jerk * jerk) / kActionDim;
  if ((c.s_standoff > 0.0 || c.s_elevation > 0.0) && view.tri.valid && view.ego.has_data) {
    const Eigen::Vector3d p_ego(e.p_W[0], e.p_W[1], e.p_W[2]);
    const Eigen::Vector3d to_target = view.tri.p_WT - p_ego;
    r.standoff = -c.s_standoff * dt * std::max(0.0, 1.0 - to_target.norm() / c.d_standoff_m);
    const double elevation = std::atan2(to_target.z(), to_target.head<2>().norm());
    const double limit = DegToRad(c.elevation_limit_deg);
    r.elevation =
        -c.s_elevation * dt * std::max(0.0, (elevation - limit) / (std::numbers::pi / 2 - limit));
  }
  return r;
}

}  // namespace datri::agents
