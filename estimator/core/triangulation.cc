#include "estimator/core/triangulation.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace datri::estimator {

const char* ToString(InvalidReason reason) {
  switch (reason) {
    case InvalidReason::kNone:
      return "ok";
    case InvalidReason::kTooFewCameras:
      return "too_few_cameras";
    case InvalidReason::kTooManyCameras:
      return "too_many_cameras";
    case InvalidReason::kInvalidInput:
      return "invalid_input";
    case InvalidReason::kParallelRays:
      return "parallel_rays";
    case InvalidReason::kIllConditioned:
      return "ill_conditioned";
    case InvalidReason::kBehindCamera:
      return "behind_camera";
    case InvalidReason::kSingularCovariance:
      return "singular_covariance";
  }
  return "unknown";
}

namespace {

bool IsFinite(const CameraObservation& c) {
  return c.p_WC.allFinite() && c.R_WC.allFinite() && c.uv.allFinite() && std::isfinite(c.fx) &&
         std::isfinite(c.fy) && std::isfinite(c.cx) && std::isfinite(c.cy) && c.fx > 0.0 &&
         c.fy > 0.0;
}

// Inverse of a symmetric positive-definite 3x3 by cofactors; false unless det > 0 and finite.
bool InvertSpd(const Eigen::Matrix3d& a, Eigen::Matrix3d* inv) {
  const double c00 = a(1, 1) * a(2, 2) - a(1, 2) * a(1, 2);
  const double c01 = a(0, 2) * a(1, 2) - a(0, 1) * a(2, 2);
  const double c02 = a(0, 1) * a(1, 2) - a(0, 2) * a(1, 1);
  const double det = a(0, 0) * c00 + a(0, 1) * c01 + a(0, 2) * c02;
  if (!(det > 0.0) || !std::isfinite(det)) return false;
  const double c11 = a(0, 0) * a(2, 2) - a(0, 2) * a(0, 2);
  const double c12 = a(0, 1) * a(0, 2) - a(0, 0) * a(1, 2);
  const double c22 = a(0, 0) * a(1, 1) - a(0, 1) * a(0, 1);
  const double s = 1.0 / det;
  *inv << c00 * s, c01 * s, c02 * s,  //
      c01 * s, c11 * s, c12 * s,      //
      c02 * s, c12 * s, c22 * s;
  return inv->allFinite();
}

// sin^2 of an angle in degrees, remembering the last argument (the configured minimum ray
// angle rarely changes, and the sine is a noticeable part of a two-view triangulation).
double SinSquaredDeg(double deg) {
  thread_local double last_deg = 0.0;
  thread_local double last_sin2 = 0.0;
  if (deg != last_deg) {
    const double s = std::sin(deg * std::numbers::pi / 180.0);
    last_sin2 = s * s;
    last_deg = deg;
  }
  return last_sin2;
}

TriangulationResult Invalid(InvalidReason reason) {
  TriangulationResult r;
  r.valid = false;
  r.reason = reason;
  return r;
}

}  // namespace

Eigen::Vector3d SymmetricEigenvalues(const Eigen::Matrix3d& a) {
  const double p1 = a(0, 1) * a(0, 1) + a(0, 2) * a(0, 2) + a(1, 2) * a(1, 2);
  const double q = a.trace() / 3.0;
  if (p1 <= 1e-300) {
    Eigen::Vector3d d = a.diagonal();
    std::sort(d.data(), d.data() + 3, [](double x, double y) { return x > y; });
    return d;
  }
  const double p2 = (a(0, 0) - q) * (a(0, 0) - q) + (a(1, 1) - q) * (a(1, 1) - q) +
                    (a(2, 2) - q) * (a(2, 2) - q) + 2.0 * p1;
  const double p = std::sqrt(p2 / 6.0);
  const Eigen::Matrix3d b = (a - q * Eigen::Matrix3d::Identity()) / p;
  const double r = std::clamp(b.determinant() / 2.0, -1.0, 1.0);
  const double phi = std::acos(r) / 3.0;
  const double e1 = q + 2.0 * p * std::cos(phi);
  const double e3 = q + 2.0 * p * std::cos(phi + 2.0 * std::numbers::pi / 3.0);
  const double e2 = 3.0 * q - e1 - e3;
  return {e1, e2, e3};
}

TriangulationResult TriangulateRays(std::span<const CameraObservation> cams,
                                    const EstimatorConfig& config) {
  const int n = static_cast<int>(cams.size());
  if (n < 2) return Invalid(InvalidReason::kTooFewCameras);
  if (n > kMaxCameras) return Invalid(InvalidReason::kTooManyCameras);

  Eigen::Vector3d dirs[kMaxCameras];
  Eigen::Matrix3d sum_p = Eigen::Matrix3d::Zero();
  Eigen::Vector3d sum_pp = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const CameraObservation& c = cams[i];
    if (!IsFinite(c)) return Invalid(InvalidReason::kInvalidInput);
    dirs[i] = RayDirectionWorld(c);
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - dirs[i] * dirs[i].transpose();
    sum_p += p;
    sum_pp.noalias() += p * c.p_WC;
  }

  // Widest pair of rays, as lines: |d_i x d_j| = sin of the angle between them.
  const double sin2_min = SinSquaredDeg(config.min_ray_angle_deg);
  double max_sin2 = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      max_sin2 = std::max(max_sin2, dirs[i].cross(dirs[j]).squaredNorm());
  if (max_sin2 < sin2_min || max_sin2 <= 0.0) return Invalid(InvalidReason::kParallelRays);

  // 2-norm condition number lambda_max / lambda_min of sum_i P_i. First the cheap upper bound
  // trace * c2 / det (c2: sum of the principal 2x2 minors), at most 9 times the true value;
  // only when it exceeds the cap are the eigenvalues computed (the smallest as
  // det / (e1 e2), which keeps its relative accuracy when it is tiny).
  const double det = sum_p.determinant();
  if (!(det > 0.0)) return Invalid(InvalidReason::kIllConditioned);
  const double c2 = sum_p(0, 0) * sum_p(1, 1) - sum_p(0, 1) * sum_p(0, 1) +
                    sum_p(0, 0) * sum_p(2, 2) - sum_p(0, 2) * sum_p(0, 2) +
                    sum_p(1, 1) * sum_p(2, 2) - sum_p(1, 2) * sum_p(1, 2);
  if (!(sum_p.trace() * c2 <= config.max_condition_number * det)) {
    const Eigen::Vector3d eig = SymmetricEigenvalues(sum_p);
    if (!(eig(1) > 0.0)) return Invalid(InvalidReason::kIllConditioned);
    const double lambda_min = det / (eig(0) * eig(1));
    if (!(eig(0) <= config.max_condition_number * lambda_min))
      return Invalid(InvalidReason::kIllConditioned);
  }

  Eigen::Matrix3d inv;
  if (!InvertSpd(sum_p, &inv)) return Invalid(InvalidReason::kIllConditioned);
  const Eigen::Vector3d x = inv * sum_pp;
  if (!x.allFinite()) return Invalid(InvalidReason::kIllConditioned);

  for (int i = 0; i < n; ++i) {
    const double depth = cams[i].R_WC.col(2).dot(x - cams[i].p_WC);
    if (!(depth >= config.min_depth) || !(depth > 0.0)) return Invalid(InvalidReason::kBehindCamera);
  }

  TriangulationResult r;
  r.valid = true;
  r.reason = InvalidReason::kNone;
  r.p_WT = x;
  return r;
}

bool MultiSourceCovariance(std::span<const CameraObservation> cams, const Eigen::Vector3d& p_WT,
                           const NoiseSigmas& s, Eigen::Matrix3d* cov) {
  const double var_pix = s.pixel * s.pixel + s.principal * s.principal + kResidualVarianceFloorPx2;
  const double var_pos = s.position * s.position;
  const double var_att = s.attitude * s.attitude;
  const double var_gim = s.gimbal * s.gimbal;
  const double var_focal_abs = s.focal * s.focal;
  const double frac2 = s.focal_fraction * s.focal_fraction;

  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (const CameraObservation& c : cams) {
    // The blocks of ComputeJacobians (camera_observation.cc), fused: Sigma_resid = sigma_pix^2 I
    // + J_theta diag(sigma_theta^2) J_theta^T expanded per block; the principal point block is
    // the identity, so it joins the pixel term.
    const Eigen::Vector3d d_w = p_WT - c.p_WC;
    const Eigen::Vector3d x_c = c.R_WC.transpose() * d_w;
    const double inv_z = 1.0 / x_c.z();
    const double xn = x_c.x() * inv_z;
    const double yn = x_c.y() * inv_z;
    Matrix23d a;
    a << c.fx * inv_z, 0.0, -c.fx * xn * inv_z,  //
        0.0, c.fy * inv_z, -c.fy * yn * inv_z;
    const Matrix23d j_x = a * c.R_WC.transpose();
    Eigen::Matrix3d skew;
    skew << 0.0, -x_c.z(), x_c.y(),  //
        x_c.z(), 0.0, -x_c.x(),      //
        -x_c.y(), x_c.x(), 0.0;
    const Matrix23d j_att = a * skew;
    Eigen::Matrix2d j_gim;
    j_gim.col(0) = -(j_x * Eigen::Vector3d(-d_w.y(), d_w.x(), 0.0));
    j_gim.col(1) = a * Eigen::Vector3d(0.0, x_c.z(), -x_c.y());
    Eigen::Matrix2d sr = var_pos * (j_x * j_x.transpose());
    sr.noalias() += var_att * (j_att * j_att.transpose());
    sr.noalias() += var_gim * (j_gim * j_gim.transpose());
    sr(0, 0) += var_pix + (var_focal_abs + frac2 * c.fx * c.fx) * xn * xn;
    sr(1, 1) += var_pix + (var_focal_abs + frac2 * c.fy * c.fy) * yn * yn;
    const double det = sr(0, 0) * sr(1, 1) - sr(0, 1) * sr(1, 0);
    if (!(det > 0.0)) return false;
    Eigen::Matrix2d w;
    w << sr(1, 1), -sr(0, 1), -sr(1, 0), sr(0, 0);
    w /= det;
    const Eigen::Matrix<double, 3, 2> jt_w = j_x.transpose() * w;
    h.noalias() += jt_w * j_x;
  }
  Eigen::Matrix3d out;
  if (!InvertSpd(0.5 * (h + h.transpose()), &out)) return false;
  *cov = out;
  return true;
}

bool AngularOnlyCovariance(std::span<const CameraObservation> cams, const Eigen::Vector3d& p_WT,
                           double sigma_pixel, Eigen::Matrix3d* cov) {
  const double var_pix = sigma_pixel * sigma_pixel + kResidualVarianceFloorPx2;
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  for (const CameraObservation& c : cams) {
    const Eigen::Vector3d d = p_WT - c.p_WC;
    const double r2 = d.squaredNorm();
    if (!(r2 > 0.0)) return false;
    const double f = 0.5 * (c.fx + c.fy);
    const double var_theta = var_pix / (f * f);
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - d * d.transpose() / r2;
    info += p / (var_theta * r2);
  }
  Eigen::Matrix3d out;
  if (!InvertSpd(info, &out)) return false;
  *cov = out;
  return true;
}

TriangulationResult Triangulate(std::span<const CameraObservation> cams,
                                const EstimatorConfig& config, CovarianceModel model) {
  TriangulationResult r = TriangulateRays(cams, config);
  if (!r.valid) return r;
  Eigen::Matrix3d cov;
  const bool ok = model == CovarianceModel::kMultiSource
                      ? MultiSourceCovariance(cams, r.p_WT, config.sigma, &cov)
                      : AngularOnlyCovariance(cams, r.p_WT, config.sigma.pixel, &cov);
  if (!ok) return Invalid(InvalidReason::kSingularCovariance);
  r.cov = cov;
  r.sqrt_trace = std::sqrt(std::max(0.0, cov.trace()));
  return r;
}

}  // namespace datri::estimator
