// Pinhole camera with linear optical zoom (paper eq. 7): u = fx X/Z + cx, v = fy Y/Z + cy,
// f = zoom * f0, for X_C = (X, Y, Z) in the camera frame (OpenCV axes, see frames.h).
// The image spans [0, width_px] x [0, height_px] in continuous pixel coordinates, so with the
// principal point at the centre the left/right image edges are at the half field of view.
// All functions are allocation-free and do not throw.
#pragma once

#include <Eigen/Core>

#include "agents/core/agent_state.h"
#include "agents/core/config.h"

namespace datri::agents {

struct Intrinsics {
  double fx = 0.0;  // [px]
  double fy = 0.0;  // [px]
  double cx = 0.0;  // [px]
  double cy = 0.0;  // [px]

  Eigen::Matrix3d K() const {
    Eigen::Matrix3d k;
    k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    return k;
  }
};

// Intrinsics at the given zoom factor (f = zoom * f0, principal point unchanged).
Intrinsics IntrinsicsAtZoom(const CameraConfig& config, double zoom);

// Camera pose in world: camera-to-world rotation and the optical centre.
struct CameraPose {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();
};

// The optical centre sits at the body origin (the gimbal offset, a few cm, is neglected), and
// R_WC = R_WB(yaw) Rz(pan) Ry(-tilt) R_BC0 with the yaw taken from q_WB.
CameraPose CameraPoseFromState(const AgentState& state);
// The same with the yaw of q_WB given (YawFromQuat(state.q_WB)), for callers that need it twice.
CameraPose CameraPoseFromState(const AgentState& state, double yaw);

struct Projection {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // [px]; (0, 0) when !in_front
  double depth = 0.0;                            // Z in the camera frame [m]
  bool in_front = false;                         // depth > kMinDepth
};

inline constexpr double kMinDepth = 1e-6;  // [m]

Projection Project(const CameraPose& pose, const Intrinsics& intr, const Eigen::Vector3d& p_W);

// Unit ray direction in world through pixel uv.
Eigen::Vector3d Unproject(const CameraPose& pose, const Intrinsics& intr,
                          const Eigen::Vector2d& uv);

// True if uv lies inside the image [0, width] x [0, height].
bool InFov(const Eigen::Vector2d& uv, const CameraConfig& config);

// Side of the square box of a sphere of the given diameter at the given depth: f*diameter/depth
// (uses fx; 0 for depth <= kMinDepth).
double BoxSidePx(const Intrinsics& intr, double depth, double diameter);

}  // namespace datri::agents
