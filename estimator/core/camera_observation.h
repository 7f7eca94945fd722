// One camera's detection of the target as the estimator sees it, and the pinhole model the
// estimator linearises (paper eq. 7). Frames: world W is ENU (z up); camera C is OpenCV
// (x right, y down, z forward); R_WC maps camera coordinates to world; pixels as OpenCV
// (u to the right, v down, origin at the top-left pixel's centre).
#pragma once

#include <Eigen/Core>

namespace datri::estimator {

// The most cameras one triangulation takes (fixed so that the hot path never allocates): a
// whole team of agents::kMaxAgents.
inline constexpr int kMaxCameras = 16;

struct CameraObservation {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();      // m, camera centre in world
  Eigen::Matrix3d R_WC = Eigen::Matrix3d::Identity();  // camera-to-world rotation
  double fx = 1.0;                                     // px, focal length along u
  double fy = 1.0;                                     // px, focal length along v
  double cx = 0.0;                                     // px, principal point u
  double cy = 0.0;                                     // px, principal point v
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();        // px, detected target centre
};

// Number of nuisance parameters per camera in J_theta, in this order.
inline constexpr int kNumNuisance = 12;
inline constexpr int kNuisancePosition = 0;   // 3: camera position, world x, y, z (m)
inline constexpr int kNuisanceAttitude = 3;   // 3: small rotation about camera x, y, z (rad)
inline constexpr int kNuisanceGimbal = 6;     // 2: pan about world z, tilt about camera x (rad)
inline constexpr int kNuisanceFocal = 8;      // 2: fx, fy (px)
inline constexpr int kNuisancePrincipal = 10; // 2: cx, cy (px)

using Matrix23d = Eigen::Matrix<double, 2, 3>;
using NuisanceJacobian = Eigen::Matrix<double, 2, kNumNuisance>;

// Meaning of each nuisance perturbation (the true camera in terms of the nominal one):
//   position:  p_WC' = p_WC + dp
//   attitude:  R_WC' = R_WC Exp(dphi)           (rotation in the camera frame)
//   pan:       R_WC' = Rz(dalpha) R_WC          (about world up; agents fly level)
//   tilt:      R_WC' = R_WC Rx(dbeta)           (about camera x; positive looks up)
//   focal:     fx' = fx + dfx, fy' = fy + dfy
//   principal: cx' = cx + dcx, cy' = cy + dcy

// The point in camera coordinates, X_C = R_WC^T (p_WT - p_WC).
inline Eigen::Vector3d PointInCamera(const CameraObservation& cam, const Eigen::Vector3d& p_WT) {
  return cam.R_WC.transpose() * (p_WT - cam.p_WC);
}

// Pinhole projection of a world point (eq. 7); undefined for depth <= 0.
inline Eigen::Vector2d Project(const CameraObservation& cam, const Eigen::Vector3d& p_WT) {
  const Eigen::Vector3d x_c = PointInCamera(cam, p_WT);
  return {cam.fx * x_c.x() / x_c.z() + cam.cx, cam.fy * x_c.y() / x_c.z() + cam.cy};
}

// Unit ray direction in world through the detected pixel.
inline Eigen::Vector3d RayDirectionWorld(const CameraObservation& cam) {
  const Eigen::Vector3d d_c((cam.uv.x() - cam.cx) / cam.fx, (cam.uv.y() - cam.cy) / cam.fy, 1.0);
  return (cam.R_WC * d_c).normalized();
}

struct ProjectionJacobians {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // px, predicted projection
  double depth = 0.0;                            // m, z of the point in the camera frame
  Matrix23d J_X = Matrix23d::Zero();             // d uv / d p_WT (px/m)
  NuisanceJacobian J_theta = NuisanceJacobian::Zero();  // d uv / d theta, layout above
};

// Jacobians of the projection of p_WT at the nominal camera (depth must be > 0).
ProjectionJacobians ComputeJacobians(const CameraObservation& cam, const Eigen::Vector3d& p_WT);

}  // namespace datri::estimator
