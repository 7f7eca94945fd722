// Reference frames of datri, stated once for the whole project. Every module uses these.
//
//   World W  : ENU. x east, y north, z up. Origin on the ground at the arena centre.
//   Body  B  : FLU. x forward, y left, z up. Agents fly level (the camera is gimbal-stabilised),
//              so the attitude q_WB (w, x, y, z) is a pure yaw rotation psi about z and the body
//              angular velocity is omega_B = (0, 0, psi_dot).
//   Camera C : OpenCV. x right, y down, z forward (optical axis).
//   Gimbal   : pan alpha rotates about body z (positive = left / counter-clockwise seen from
//              above); tilt beta positive = camera looking up. With alpha = beta = 0 the camera
//              looks along body x.
//
//   R_WC = R_WB * Rz(alpha) * Ry(-beta) * R_BC0,
//   R_BC0 = [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]  (columns are the camera axes in body
//           coordinates: x_C = -y_B, y_C = -z_B, z_C = x_B).
//
// Monogram notation: R_AB maps coordinates in frame B to frame A (v_A = R_AB * v_B); p_AB is
// the position of B's origin in A. All angles in radians unless a name says _deg.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace datri::agents {

inline Eigen::Matrix3d RotZ(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

inline Eigen::Matrix3d RotY(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}

// Camera axes at zero gimbal angles, in body coordinates (see the block above).
inline Eigen::Matrix3d RBC0() {
  Eigen::Matrix3d r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return r;
}

// Body-to-world rotation of a level vehicle with yaw psi.
inline Eigen::Matrix3d RWBFromYaw(double yaw) { return RotZ(yaw); }

// Camera-to-body rotation for gimbal pan alpha and tilt beta.
inline Eigen::Matrix3d RBCFromGimbal(double pan, double tilt) {
  return RotZ(pan) * RotY(-tilt) * RBC0();
}

// Camera-to-world rotation.
inline Eigen::Matrix3d RWCFromYawPanTilt(double yaw, double pan, double tilt) {
  return RotZ(yaw) * RBCFromGimbal(pan, tilt);
}

// Pure-yaw quaternion (Eigen stores x, y, z, w internally; use .w() etc. for components).
inline Eigen::Quaterniond QuatFromYaw(double yaw) {
  return Eigen::Quaterniond(std::cos(0.5 * yaw), 0.0, 0.0, std::sin(0.5 * yaw));
}

// Yaw of a quaternion (the heading of its body x axis projected on the ground plane), in
// (-pi, pi]. Exact for pure-yaw quaternions.
inline double YawFromQuat(const Eigen::Quaterniond& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

// Wraps an angle to (-pi, pi].
inline double WrapAngle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - std::numbers::pi;
}

inline constexpr double DegToRad(double deg) { return deg * std::numbers::pi / 180.0; }
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace datri::agents
