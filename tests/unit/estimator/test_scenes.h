// Scene helpers shared by the estimator tests: cameras aimed at points, and an independent
// pinhole model with explicitly perturbed parameters (the references the estimator is tested
// against never call the code under test).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "estimator/core/camera_observation.h"

namespace datri::estimator::test {

inline constexpr double kF0 = 1108.5;  // px, 60 deg horizontal FoV over 1280 px

// Camera at p_WC looking at `aim` (x right, y down, world up z), 1280x720 image, focal f.
inline CameraObservation LookAt(const Eigen::Vector3d& p_WC, const Eigen::Vector3d& aim,
                                double f = kF0) {
  CameraObservation c;
  const Eigen::Vector3d z = (aim - p_WC).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  c.R_WC.col(0) = x;
  c.R_WC.col(1) = z.cross(x);
  c.R_WC.col(2) = z;
  c.p_WC = p_WC;
  c.fx = c.fy = f;
  c.cx = 640.0;
  c.cy = 360.0;
  return c;
}

// Reference projection, written out independently of estimator::Project.
inline Eigen::Vector2d RefProject(const Eigen::Vector3d& p_WC, const Eigen::Matrix3d& R_WC,
                                  double fx, double fy, double cx, double cy,
                                  const Eigen::Vector3d& p_WT) {
  const Eigen::Vector3d x = R_WC.transpose() * (p_WT - p_WC);
  return {fx * x(0) / x(2) + cx, fy * x(1) / x(2) + cy};
}

// Nuisance vector layout of estimator::ComputeJacobians: position(3), attitude(3), pan, tilt,
// fx, fy, cx, cy. Applies exact (not linearised) perturbations as documented there.
inline CameraObservation Perturb(const CameraObservation& c,
                                 const Eigen::Matrix<double, 12, 1>& t) {
  CameraObservation o = c;
  o.p_WC = c.p_WC + t.segment<3>(0);
  const Eigen::Vector3d phi = t.segment<3>(3);
  Eigen::Matrix3d exp_phi = Eigen::Matrix3d::Identity();
  if (phi.norm() > 0) exp_phi = Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix();
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(t(6), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d rx = Eigen::AngleAxisd(t(7), Eigen::Vector3d::UnitX()).toRotationMatrix();
  o.R_WC = rz * c.R_WC * exp_phi * rx;
  o.fx = c.fx + t(8);
  o.fy = c.fy + t(9);
  o.cx = c.cx + t(10);
  o.cy = c.cy + t(11);
  return o;
}

inline Eigen::Vector2d RefProject(const CameraObservation& c, const Eigen::Vector3d& p_WT) {
  return RefProject(c.p_WC, c.R_WC, c.fx, c.fy, c.cx, c.cy, p_WT);
}

}  // namespace datri::estimator::test
