// JSON front end of datri-triangulate: parse and validate a request, run the estimator, and
// build the JSON answer. Errors throw datri::ConfigError naming the field
// ("cameras[1].R_WC: not orthonormal").
//
// Request:
//   {"cameras": [{"p_WC": [x, y, z], "R_WC": [[..], [..], [..]], "fx": f, "fy": f,
//                 "cx": c, "cy": c, "uv": [u, v]}, ...],          (2 .. kMaxCameras cameras)
//    "sigma": {"pixel": px, "position": m, "attitude": rad, "gimbal": rad, "focal": px,
//              "focal_fraction": 1, "principal": px}}             (optional; a missing sigma is 0)
// Answer:
//   {"valid": bool, "reason": "...", "p_WT": [x, y, z], "cov": [[3x3]],
//    "cov_angular_only": [[3x3]]}                     (p_WT and covariances null when invalid)
#pragma once

#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "estimator/core/camera_observation.h"
#include "estimator/core/config.h"

namespace datri::estimator {

struct TriangulateRequest {
  std::vector<CameraObservation> cameras;
  NoiseSigmas sigma;  // every component zero unless given
};

// Tolerance on |R^T R - I| (max element) and on |det R - 1|.
inline constexpr double kRotationTolerance = 1e-6;

TriangulateRequest ParseTriangulateRequest(const nlohmann::json& j);
// Parses text first; malformed JSON throws ConfigError("<input>", "malformed JSON: ...").
TriangulateRequest ParseTriangulateRequest(std::string_view text);

nlohmann::json RunTriangulateRequest(const TriangulateRequest& request,
                                     const EstimatorConfig& config = EstimatorConfig());

}  // namespace datri::estimator
