// What one agent shares about itself each step: its state and its own detection, as a flat
// record of doubles so the channel pipeline can carry it (and add per-field noise) unchanged.
// The same record travels on the ego stream (to the agent itself, small delays) and on every
// inter-agent stream (full delays); a receiver rebuilds the sender's camera ray from it.
#pragma once

#include <array>

#include "agents/core/agent_state.h"
#include "agents/core/base/rng.h"
#include "agents/core/camera.h"
#include "agents/core/config.h"
#include "agents/core/detection.h"
#include "estimator/core/camera_observation.h"
#include "estimator/core/config.h"

namespace datri::agents {

struct AgentRecord {
  double p_W[3] = {0, 0, 0};  // position in world [m]
  double v_W[3] = {0, 0, 0};  // velocity in world [m/s]
  double yaw = 0.0;           // heading psi [rad]
  double yaw_rate = 0.0;      // psi_dot [rad/s]
  double pan = 0.0;           // gimbal pan [rad]
  double tilt = 0.0;          // gimbal tilt [rad]
  double zoom = 1.0;          // zoom factor [-]
  double det_valid = 0.0;     // 1 when the agent's own detection of the target is valid
  double u = 0.0;             // detected box centre [px]
  double v = 0.0;             // detected box centre [px]
  double box_px = 0.0;        // detected box side [px]
  // 1 when the detector's random miss draw fell, whatever the geometry (Detection::miss_drawn):
  // simulator bookkeeping for the validity ceiling, kept at 16 doubles (128 bytes). A record
  // rebuilt from the wire leaves it 0; nothing acts on it.
  double miss_drawn = 0.0;
};
static_assert(sizeof(AgentRecord) == 16 * sizeof(double));

// Record of the true state and the true (noise-free) projection of a valid detection.
AgentRecord MakeRecord(const AgentState& state, const Detection& detection);

// The perception noise of the noisy path, 1 sigma per field at s_noise = 1 (paper: "per-field
// Gaussian noise with standard deviations matching the covariance model"): position, attitude
// (on yaw), gimbal (on pan and tilt), focal (as a relative error on zoom), pixel (on u, v).
struct RecordNoise {
  double position_m = 0.5;
  double velocity_mps = 0.2;
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.01;
  double gimbal_rad = 0.0;
  double zoom_fraction = 0.0;
  double pixel_px = 0.0;
};
// Noise sigmas consistent with the estimator's covariance budget.
RecordNoise RecordNoiseFromSigmas(const estimator::NoiseSigmas& sigma, double velocity_mps);

// noisy = clean + s_noise * N(0, sigma^2) per field; the valid flag and box size are kept.
// Allocation-free.
void AddRecordNoise(const AgentRecord& clean, AgentRecord& noisy, const RecordNoise& noise,
                    double s_noise, Rng& rng);

// The camera pose and intrinsics at capture, and the detected pixel, of a record: what the
// estimator needs for the sender's ray and its Jacobians.
estimator::CameraObservation CameraObservationFromRecord(const AgentRecord& r,
                                                         const CameraConfig& camera);

inline bool HasDetection(const AgentRecord& r) { return r.det_valid > 0.5; }

}  // namespace datri::agents
