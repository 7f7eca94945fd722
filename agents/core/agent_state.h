// Agent state x in R^16 and action a in [-1, 1]^7 (paper eq. 1). Frames: see frames.h.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>

namespace datri::agents {

inline constexpr std::size_t kAgentStateDim = 16;
inline constexpr std::size_t kActionDim = 7;

// Indices into the flat state array (the paper's order).
inline constexpr std::size_t kStatePos = 0;     // p_W x, y, z   [m]
inline constexpr std::size_t kStateVel = 3;     // v_W x, y, z   [m/s]
inline constexpr std::size_t kStateQuat = 6;    // q_WB w, x, y, z
inline constexpr std::size_t kStateOmega = 10;  // omega_B x, y, z [rad/s]
inline constexpr std::size_t kStatePan = 13;    // [rad]
inline constexpr std::size_t kStateTilt = 14;   // [rad]
inline constexpr std::size_t kStateZoom = 15;   // [-], >= 1

struct AgentState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();      // body origin in world [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();      // velocity in world [m/s]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // pure yaw
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();  // body angular velocity [rad/s]
  double pan = 0.0;   // gimbal pan alpha [rad], positive left
  double tilt = 0.0;  // gimbal tilt beta [rad], positive up
  double zoom = 1.0;  // optical zoom factor z >= 1

  std::array<double, kAgentStateDim> ToArray() const {
    return {p_W.x(),     p_W.y(),     p_W.z(),     v_W.x(), v_W.y(), v_W.z(),
            q_WB.w(),    q_WB.x(),    q_WB.y(),    q_WB.z(), omega_B.x(), omega_B.y(),
            omega_B.z(), pan,         tilt,        zoom};
  }

  static AgentState FromArray(const std::array<double, kAgentStateDim>& a) {
    AgentState s;
    s.p_W = {a[0], a[1], a[2]};
    s.v_W = {a[3], a[4], a[5]};
    s.q_WB = Eigen::Quaterniond(a[6], a[7], a[8], a[9]);
    s.omega_B = {a[10], a[11], a[12]};
    s.pan = a[13];
    s.tilt = a[14];
    s.zoom = a[15];
    return s;
  }
};

// Normalised action, each component in [-1, 1] (out-of-range values are clipped by the
// dynamics). Velocity commands are in the world frame.
using Action = std::array<double, kActionDim>;
inline constexpr std::size_t kActVx = 0;
inline constexpr std::size_t kActVy = 1;
inline constexpr std::size_t kActVz = 2;
inline constexpr std::size_t kActYawRate = 3;
inline constexpr std::size_t kActPanRate = 4;
inline constexpr std::size_t kActTiltRate = 5;
inline constexpr std::size_t kActZoomRate = 6;

}  // namespace datri::agents
