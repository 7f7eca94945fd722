// Simulated detector: a bounding box around the target sphere, with Gaussian pixel noise on the
// box centre and random missed detections. Allocation-free, never throws, never logs.
//
// Checks, in order (the first failing one is the reason): the target is in front of the camera
// (positive depth), within range_limit of the camera, its true projected centre inside the
// image, its box side f*diameter/depth at least min_box_px; then the detection is missed with
// probability miss_probability * miss_prob_scale. A valid detection's centre carries N(0, s^2)
// noise per axis with s = pixel_sigma_px * pixel_noise_scale (the noisy centre may fall a few
// pixels outside the image). Every call draws the same number of random variates whatever the
// outcome, so a world's random stream does not depend on the geometry.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "agents/core/base/rng.h"
#include "agents/core/camera.h"
#include "agents/core/config.h"

namespace datri::agents {

enum class DetectionReason : std::uint8_t {
  kOk = 0,
  kBehind = 1,
  kOutOfFov = 2,
  kTooFar = 3,
  kTooSmall = 4,
  kMissed = 5,
};

struct Detection {
  bool valid = false;
  double u = 0.0;          // noisy box centre [px]
  double v = 0.0;          // noisy box centre [px]
  double w_px = 0.0;       // box width [px]
  double h_px = 0.0;       // box height [px]
  double area_norm = 0.0;  // box area / image area
  DetectionReason reason = DetectionReason::kBehind;
  // The random miss draw fell below the miss probability, whatever the geometry: the detection
  // would have been missed even with the target in view. Lets the simulator measure the ceiling
  // that random misses put on validity for any policy; not part of a detector's output on the wire.
  bool miss_drawn = false;
};

// pixel_noise_scale and miss_prob_scale (curriculum factors) are clamped to [0, 1].
Detection Detect(const CameraPose& pose, const Intrinsics& intr, const Eigen::Vector3d& p_WT,
                 const CameraConfig& camera, const DetectionConfig& config,
                 double pixel_noise_scale, double miss_prob_scale, Rng& rng);

// Observation features of a detection: centre normalised to [-1, 1]^2 ((-1, -1) = top-left
// image corner, clamped), the box area fraction, and the valid flag. All zero when invalid.
struct DetectionFeatures {
  double u_norm = 0.0;
  double v_norm = 0.0;
  double area_norm = 0.0;
  double valid = 0.0;  // 1 or 0, as a number so it goes straight into an observation vector
};

DetectionFeatures MakeDetectionFeatures(const Detection& det, const CameraConfig& camera);

}  // namespace datri::agents
