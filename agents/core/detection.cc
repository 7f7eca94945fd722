#include "agents/core/detection.h"

#include <algorithm>
#include <cmath>

namespace datri::agents {
namespace {

double Clamp01(double x) { return std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.0; }

}  // namespace

Detection Detect(const CameraPose& pose, const Intrinsics& intr, const Eigen::Vector3d& p_WT,
                 const CameraConfig& camera, const DetectionConfig& config,
                 double pixel_noise_scale, double miss_prob_scale, Rng& rng) {
  // Fixed number of draws per call.
  const double miss_draw = rng.Uniform();
  const double noise_u = rng.Normal();
  const double noise_v = rng.Normal();

  Detection det;
  det.miss_drawn = miss_draw < config.miss_probability * Clamp01(miss_prob_scale);
  const Projection proj = Project(pose, intr, p_WT);
  if (!proj.in_front) {
    det.reason = DetectionReason::kBehind;
    return det;
  }
  if ((p_WT - pose.p_WC).norm() > config.range_limit) {
    det.reason = DetectionReason::kTooFar;
    return det;
  }
  if (!InFov(proj.uv, camera)) {
    det.reason = DetectionReason::kOutOfFov;
    return det;
  }
  const double w = intr.fx * config.target_diameter / proj.depth;
  const double h = intr.fy * config.target_diameter / proj.depth;
  if (std::min(w, h) < config.min_box_px) {
    det.reason = DetectionReason::kTooSmall;
    return det;
  }
  if (det.miss_drawn) {
    det.reason = DetectionReason::kMissed;
    return det;
  }
  const double sigma = config.pixel_sigma_px * Clamp01(pixel_noise_scale);
  det.valid = true;
  det.reason = DetectionReason::kOk;
  det.u = proj.uv.x() + sigma * noise_u;
  det.v = proj.uv.y() + sigma * noise_v;
  det.w_px = w;
  det.h_px = h;
  det.area_norm = (w * h) / (static_cast<double>(camera.width_px) * camera.height_px);
  return det;
}

DetectionFeatures MakeDetectionFeatures(const Detection& det, const CameraConfig& camera) {
  DetectionFeatures f;
  if (!det.valid) return f;
  f.u_norm = std::clamp(2.0 * det.u / camera.width_px - 1.0, -1.0, 1.0);
  f.v_norm = std::clamp(2.0 * det.v / camera.height_px - 1.0, -1.0, 1.0);
  f.area_norm = std::clamp(det.area_norm, 0.0, 1.0);
  f.valid = 1.0;
  return f;
}

}  // namespace datri::agents
