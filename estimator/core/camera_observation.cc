#include "estimator/core/camera_observation.h"

namespace datri::estimator {

ProjectionJacobians ComputeJacobians(const CameraObservation& cam, const Eigen::Vector3d& p_WT) {
  ProjectionJacobians out;
  const Eigen::Vector3d x_c = PointInCamera(cam, p_WT);
  const double inv_z = 1.0 / x_c.z();
  const double xn = x_c.x() * inv_z;
  const double yn = x_c.y() * inv_z;
  out.depth = x_c.z();
  out.uv = {cam.fx * xn + cam.cx, cam.fy * yn + cam.cy};

  // d uv / d X_C.
  Matrix23d a;
  a << cam.fx * inv_z, 0.0, -cam.fx * xn * inv_z,  //
      0.0, cam.fy * inv_z, -cam.fy * yn * inv_z;
  out.J_X.noalias() = a * cam.R_WC.transpose();

  auto& jt = out.J_theta;
  // Position: X_C = R^T (p_WT - p_WC - dp).
  jt.block<2, 3>(0, kNuisancePosition) = -out.J_X;
  // Attitude: X_C' = Exp(dphi)^T X_C ~= X_C + [X_C]x dphi.
  Eigen::Matrix3d skew;
  skew << 0.0, -x_c.z(), x_c.y(),  //
      x_c.z(), 0.0, -x_c.x(),      //
      -x_c.y(), x_c.x(), 0.0;
  jt.block<2, 3>(0, kNuisanceAttitude).noalias() = a * skew;
  // Pan about world z: X_C' = R^T Rz(-dalpha) d_W  =>  dX_C = -R^T (e_z x d_W) dalpha.
  const Eigen::Vector3d d_w = p_WT - cam.p_WC;
  const Eigen::Vector3d ez_cross_d(-d_w.y(), d_w.x(), 0.0);
  jt.col(kNuisanceGimbal).noalias() = -(out.J_X * ez_cross_d);
  // Tilt about camera x: X_C' = Rx(-dbeta) X_C  =>  dX_C = (0, z, -y) dbeta.
  jt.col(kNuisanceGimbal + 1).noalias() = a * Eigen::Vector3d(0.0, x_c.z(), -x_c.y());
  // Intrinsics.
  jt(0, kNuisanceFocal) = xn;
  jt(1, kNuisanceFocal + 1) = yn;
  jt(0, kNuisancePrincipal) = 1.0;
  jt(1, kNuisancePrincipal + 1) = 1.0;
  return out;
}

}  // namespace datri::estimator
