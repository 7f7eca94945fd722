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
// The same with the yaw of q_WB given (YawFromQuat(state.q_WB)).
AgentRecord MakeRecord(const AgentState& state, const Detection& detection, double yaw);

// The perception noise of the noisy path, 1 sigma per source at s_noise = 1, source by source
// the estimator's multi-source budget (estimator::NoiseSigmas, eqs. 10-14), so that the
// covariance the estimator reports is that of the error it is given (paper: "per-field Gaussian
// noise with standard deviations matching the covariance model"):
//   position   camera position, per world axis, on p_W                        sigma.position
//   attitude   a small camera rotation, isotropic (three axes): its component about world
//              up is a heading error, on yaw; the other two (roll and pitch, for which a level
//              vehicle's record has no field) move the detected pixel exactly as the rotated
//              camera would image the target (the rotation's homography)     sigma.attitude
//   gimbal     pan (about world up) and tilt (about camera x)                 sigma.gimbal
//   focal      one focal-length error per camera, common to fx and fy (a zoom lens scales
//              both): relative, on zoom, and absolute (px, as a zoom offset)  sigma.focal_fraction,
//                                                                              sigma.focal
//   principal  principal-point offset, on the detected pixel (the receiver uses the nominal
//              principal point, so an offset of the true one shifts the pixel) sigma.principal
//   pixel      detection noise on the box centre                              sigma.pixel
//   box        relative error of the detected box side (no triangulation reads it; the
//              monocular range f*D/box of a single record does)             box_fraction
// plus velocity and yaw rate, which no triangulation reads. The one deliberate difference from
// the covariance: the curriculum scales the injected noise by s_noise in [0, 1] while the
// estimator reports the full budget (conservative below s_noise = 1).
struct RecordNoise {
  double position_m = 0.0;
  double velocity_mps = 0.0;
  double attitude_rad = 0.0;
  double yaw_rate_radps = 0.01;
  double gimbal_rad = 0.0;
  double zoom_fraction = 0.0;  // 1, relative focal error
  double zoom_offset = 0.0;    // zoom units: absolute focal error / f0
  double principal_px = 0.0;
  double pixel_px = 0.0;
  double box_fraction = 0.0;  // relative error of the box side (the monocular range cue)
  // The camera the records come from (the attitude warp and the absolute focal term need it).
  double f0_px = 1.0;  // focal length at zoom 1
  double cx_px = 0.0;  // nominal principal point
  double cy_px = 0.0;
};
// Noise sigmas consistent with the estimator's covariance budget, for records of `camera`.
RecordNoise RecordNoiseFromSigmas(const estimator::NoiseSigmas& sigma, double velocity_mps,
                                  const CameraConfig& camera);

// The unit-variance draws of the camera pose error of one record (position per world axis,
// attitude rotation vector, pan, tilt): white, or one sample of time-correlated processes
// (world::PoseNoiseProcess). AddRecordNoise scales them by the sigmas.
struct PoseNoiseUnits {
  double position[3] = {0, 0, 0};
  double attitude[3] = {0, 0, 0};
  double pan = 0.0;
  double tilt = 0.0;
};

// noisy = clean + s_noise * (the noise above), the pose part from `pose`, the rest drawn from
// `rng` (11 variates whatever the record); the valid flag and miss flag are kept, the pixel and
// the box side are moved only when the record holds a detection. Allocation-free.
void AddRecordNoise(const AgentRecord& clean, AgentRecord& noisy, const RecordNoise& noise,
                    double s_noise, const PoseNoiseUnits& pose, Rng& rng);

// The camera pose and intrinsics at capture, and the detected pixel, of a record: what the
// estimator needs for the sender's ray and its Jacobians.
estimator::CameraObservation CameraObservationFromRecord(const AgentRecord& r,
                                                         const CameraConfig& camera);

inline bool HasDetection(const AgentRecord& r) { return r.det_valid > 0.5; }

}  // namespace datri::agents
