// The agent's view of the world and its observation vector (paper eq. 6).
//
// An AgentView holds only what agent i can know: its own held ego record (its state and
// detection through the ego stream, small delays), each teammate's held record with its AoI
// (through the inter-agent streams), the triangulation it can form from those records, and its
// previous action. The vectorized simulator and the datri-agent process both fill an AgentView
// and encode it with EncodeFrame, so a policy sees identical inputs in both.
//
// Observation frame layout (C agents, per agent, in order; see trainer/README.md):
//   ego_state       12  p/L (3), v/6 (3), cos yaw, sin yaw, yaw_rate, pan/pi, tilt/(pi/2),
//                       (zoom-1)/(z_max-1)                        (noisy, through the ego stream)
//   ego_detection    4  valid, u_norm, v_norm, box_rel = clip(ln(box/box_ref), -3, 3)/3
//   mate_j         15/16 per teammate j (ids ascending, self skipped):
//                       (p_j - p_i)/L (3), v_j/6 (3), cos/sin yaw_j, pan_j/pi, tilt_j/(pi/2),
//                       zoom_j norm, detection of j (4), [AoI_j / aoi_scale, clipped] (if use_aoi)
//   triangulation    5  valid, (p_est - p_i)/L (3), clip(log10(sqrt tr Sigma), -2, 2)/2;
//                       zeros without a triangulation, or with observation.monocular_fallback
//                       the mean monocular estimate: 0, (p_mono - p_i)/L (3), 1 (zeros if none)
//   track            9  only with observation.use_track: valid, (p_track - p_i)/L (3), v_track/6 (3),
//                       clip(log10(sqrt tr P_pos), -2, 2)/2, min(age / aoi_scale, aoi_clip): the
//                       estimator's track of the step before, predicted to this step (zeros
//                       without a track)
//   nearest_mate     8  only with observation.nearest_mate: valid, unit direction to the nearest
//                       held teammate (3), min(distance / nearest_mate_scale_m, 1), its velocity
//                       relative to the ego (3, / vel scales); zeros without a held teammate
//   prev_action      7
// With C = 2 and AoI: 12 + 4 + 16 + 5 + 7 = 44 values (53 with the track). L = observation.position_scale_m.
// Frame stacking (K frames, skip S) concatenates the frames of steps k, k-S, ..., k-(K-1)S,
// newest first.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "agents/core/agent_state.h"
#include "agents/core/config.h"
#include "agents/core/policy_file.h"
#include "agents/core/record.h"
#include "agents/core/task_config.h"
#include "estimator/core/config.h"
#include "estimator/core/triangulation.h"

namespace datri::agents {

// Most agents of a team in every runtime (the simulator, datri-agent, datri-estimator,
// datri-target, the IDL's bounded sequences). Per-agent arrays of this size hold C of them.
inline constexpr int kMaxAgents = 16;

struct HeldRecord {
  AgentRecord record;
  bool has_data = false;
  double aoi_s = 0.0;  // receiver time - generation time of the held record [s]
};

// The estimator's target track as an agent receives it (observation.use_track), predicted to
// the view's time (world::TrackForView).
struct TrackView {
  bool valid = false;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // m/s
  double sigma_m = 0.0;  // sqrt(trace) of the predicted position covariance
  double age_s = 0.0;    // view time - generation time of the newest record in the track
};

struct AgentView {
  int self = 0;        // agent id i
  int num_agents = 2;  // C
  HeldRecord ego;      // own record through the ego stream
  std::array<HeldRecord, kMaxAgents - 1> mates{};  // C - 1 used, ids ascending without self
  estimator::TriangulationResult tri;              // from ego and mates with detections
  int tri_rays = 0;                                // rays that went into tri
  TrackView track;                                 // observation.use_track only
  Action prev_action{};
};

// Agent id of the m-th teammate of agent `self`.
inline int MateId(int self, int m) { return m < self ? m : m + 1; }

// Triangulates from the view's held records (each held record with a valid detection gives one
// ray) with the configured covariance model. Allocation-free.
void TriangulateView(AgentView& view, const CameraConfig& camera,
                     const estimator::EstimatorConfig& estimator,
                     estimator::CovarianceModel model);

// Target position from one held record's detection alone: on its pixel's ray, at the depth the
// box side implies (Z = f * target_diameter / box). False without data or a detection.
bool MonocularEstimate(const HeldRecord& h, const AgentConfig& agent, Eigen::Vector3d* p_W);

// The best target position the view supports: its triangulation when valid, else the mean of
// the monocular estimates of every held record with a detection (view.tri.valid tells which).
// False when there is none.
bool BestTargetEstimate(const AgentView& view, const AgentConfig& agent, Eigen::Vector3d* p_W);

// Names and sizes of the blocks of one observation frame.
struct ObsBlock {
  std::string name;
  int dim = 0;
};
std::vector<ObsBlock> FrameLayout(int num_agents, const ObservationConfig& config);
int FrameDim(int num_agents, const ObservationConfig& config);
// The blocks of the whole observation: the frame's, once per stacked frame, named
// "<block>@t-<steps>" when stacked. What a policy file records as its obs_layout.
std::vector<ObsBlock> ObservationLayout(int num_agents, const ObservationConfig& config);
// Empty when a policy file's recorded layout matches this one (or the file records none); else
// which block differs, for an error message. Catches what the sizes alone cannot, such as a
// policy trained with observation.monocular_fallback run without it.
std::string PolicyLayoutMismatch(const std::vector<PolicyObsField>& recorded,
                                 const std::vector<ObsBlock>& expected);
int ObservationDim(int num_agents, const ObservationConfig& config);  // FrameDim * stack_k

// Writes FrameDim floats. Allocation-free.
void EncodeFrame(const AgentView& view, const AgentConfig& agent, const ObservationConfig& config,
                 const RewardConfig& reward, float* out);

// History of frames for the stacking ablation; capacity (K-1)*S + 1 frames, allocated once.
class FrameStack {
 public:
  FrameStack(int frame_dim, int stack_k, int stack_skip);
  // Starts an episode: every slot of the history holds `first` (the first frame repeated).
  void Reset(const float* first);
  void Push(const float* frame);
  // Writes K * frame_dim floats, newest first.
  void Write(float* out) const;
  int frame_dim() const { return frame_dim_; }
  // The whole history, for simulator snapshots: the newest frame's slot and all slots.
  int head() const { return head_; }
  const std::vector<float>& history() const { return frames_; }
  // Restores what head() and history() gave for a stack of the same shape; false (and
  // unchanged) when the shape differs or head is out of range.
  bool Restore(int head, const std::vector<float>& history);

 private:
  int frame_dim_, k_, skip_, capacity_;
  int head_ = 0;  // slot of the newest frame
  std::vector<float> frames_;
};

}  // namespace datri::agents
