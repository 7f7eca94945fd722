#include "agents/core/camera.h"

#include "agents/core/frames.h"

namespace datri::agents {

Intrinsics IntrinsicsAtZoom(const CameraConfig& c, double zoom) {
  const double f0 = FocalLength0Px(c);
  return Intrinsics{zoom * f0, zoom * f0, PrincipalX(c), PrincipalY(c)};
}

CameraPose CameraPoseFromState(const AgentState& s) {
  return CameraPoseFromState(s, YawFromQuat(s.q_WB));
}

CameraPose CameraPoseFromState(const AgentState& s, double yaw) {
  CameraPose pose;
  pose.p_WC = s.p_W;
  pose.R_WC = RWCFromYawPanTilt(yaw, s.pan, s.tilt);
  return pose;
}

Projection Project(const CameraPose& pose, const Intrinsics& intr, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = pose.R_WC.transpose() * (p_W - pose.p_WC);
  Projection out;
  out.depth = p_C.z();
  out.in_front = p_C.z() > kMinDepth;
  if (out.in_front) {
    out.uv = Eigen::Vector2d(intr.fx * p_C.x() / p_C.z() + intr.cx,
                             intr.fy * p_C.y() / p_C.z() + intr.cy);
  }
  return out;
}

Eigen::Vector3d Unproject(const CameraPose& pose, const Intrinsics& intr,
                          const Eigen::Vector2d& uv) {
  const Eigen::Vector3d d_C((uv.x() - intr.cx) / intr.fx, (uv.y() - intr.cy) / intr.fy, 1.0);
  return (pose.R_WC * d_C).normalized();
}

bool InFov(const Eigen::Vector2d& uv, const CameraConfig& c) {
  return uv.x() >= 0.0 && uv.x() <= c.width_px && uv.y() >= 0.0 && uv.y() <= c.height_px;
}

double BoxSidePx(const Intrinsics& intr, double depth, double diameter) {
  return depth > kMinDepth ? intr.fx * diameter / depth : 0.0;
}

}  // namespace datri::agents
