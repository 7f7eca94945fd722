// Configuration of the estimator: the validity rules of a triangulation and the 1-sigma noise
// budget of the multi-source covariance (paper, "Analytical Triangulation Covariance").
#pragma once

#include <array>
#include <numbers>
#include <string_view>

#include "agents/core/base/config_fields.h"

namespace datri::estimator {

// Which covariance a triangulation reports.
enum class CovarianceModel {
  kMultiSource,  // eqs. 10-14: pixel, pose, gimbal and intrinsics noise through the projection
  kAngularOnly,  // Gavin et al.: isotropic bearing noise sigma_theta = sigma_pixel / f per ray
};

constexpr auto EnumNames(CovarianceModel) {
  return std::to_array<EnumEntry<CovarianceModel>>(
      {{CovarianceModel::kMultiSource, "multi_source"},
       {CovarianceModel::kAngularOnly, "angular_only"}});
}

// Independent 1-sigma noise per component; every field >= 0. The defaults are the project's
// documented noise budget.
struct NoiseSigmas {
  double pixel = 2.0;      // px, detection noise on u and on v; [0, 1e3]
  double position = 0.5;   // m, camera position error per world axis; [0, 1e3]
  double attitude = 0.5 * std::numbers::pi / 180.0;  // rad, small camera rotation per camera
                                                     // axis (isotropic); [0, 0.5]
  double gimbal = 0.3 * std::numbers::pi / 180.0;  // rad, per gimbal angle: pan about world z,
                                                   // tilt about camera x; [0, 0.5]
  // The focal-length error is one number per camera, common to fx and fy (a lens, and a zoom
  // setting, scale both): an absolute part and a part relative to the camera's focal length,
  // independent of each other.
  double focal = 0.0;            // px, absolute focal-length error; [0, 1e4]
  double focal_fraction = 0.01;  // 1, focal-length error relative to that camera's focal
                                 // length; [0, 0.5]
  double principal = 2.0;  // px, error on cx and on cy; [0, 1e3]

  bool operator==(const NoiseSigmas&) const = default;
};

// The target tracker (estimator/core/tracker.h).
struct TrackerConfig {
  double accel_psd = 1.0;  // m^2/s^3, spectral density q of the white-noise acceleration of
                           // the constant-velocity model per axis; (0, 1e4]
  double init_velocity_sigma_mps = 5.0;  // m/s, 1 sigma per axis of the initial velocity
                                          // (unknown at start); (0, 1e3]
  double max_coast_s = 2.0;  // s, a track whose newest measurement is older is dropped; (0, 60]
  double max_position_sigma_m = 50.0;  // m, sqrt(trace P_pos) above this drops the track;
                                       // (0, 1e5]
  double gate_chi2 = 18.42;  // 1, innovation NIS above this is refused; 18.42 is the 99.99 %
                             // quantile of chi-square with 2 dof; (0, 1e6]
  int max_consecutive_gated = 5;  // gated measurements in a row that drop the track; [1, 1000]
  double window_s = 1.0;  // s, out-of-order measurements older than the newest by more than
                          // this are refused as too late; (0, 60]
  // s, the span of records the track in effect averages. A camera pose error that stays
  // correlated over longer than one record interval does not average out over that span, so
  // the world's tracking step (agents/world/tracking.h) counts its variance that many times
  // (min(correlation time, this) / record interval); 0 treats every record's error as
  // independent. 0.5 s is where the `paper` world's position NEES comes out consistent (2.6
  // for the scripted baseline; 9.5 with 0); [0, 60]
  double bias_memory_s = 0.5;

  bool operator==(const TrackerConfig&) const = default;
};

struct EstimatorConfig {
  double min_ray_angle_deg = 2.0;  // deg, the widest pair of rays must subtend at least this
                                   // angle (lines, so 180 deg counts as 0); [0, 90]
  double max_condition_number = 1e4;  // 1, cap on the 2-norm condition number of sum_i P_i;
                                      // with two rays at angle t it equals 2/(1 - cos t), i.e.
                                      // 3283 at 2 deg; [1, 1e15]
  double min_depth = 0.1;  // m, the point must lie at least this far in front of every
                           // camera (z in the camera frame); [0, 1e6]
  NoiseSigmas sigma;       // noise budget of the covariance
  // s, a triangulation that uses a record older than this (AoI at the estimator) is stale and
  // counts as not valid. Not in the paper, whose estimates stay valid however old their records
  // (an outage of a sender kept the last records "valid" for seconds). -1 (the default): from
  // the inter-agent link, three times its mean latency plus its mean sampling interval, at
  // least 0.5 s (0.5 s at the default link; world::StaleBoundS); 0: no bound, the paper's rule;
  // [-1, 60]
  double max_record_age_s = -1.0;
  // true: the estimate is one Gauss-Newton step of the pixel-residual weighted least squares
  // (weights from `sigma`) from the closed-form intersection, an estimate whose first-order
  // covariance is the multi-source one reported; false: the closed-form intersection itself
  // (paper eqs. 8-9), whose scatter exceeds that covariance when the rays' noise differs
  // (unequal ranges or zooms). YAML `weighted_refinement`.
  bool weighted_refinement = true;
  CovarianceModel covariance_model = CovarianceModel::kMultiSource;  // "multi_source" or
                                                                     // "angular_only" in YAML
  TrackerConfig tracker;  // the delay-compensating tracker beside the triangulation

  bool operator==(const EstimatorConfig&) const = default;
};

// Field visitors (agents/core/base/config_fields.h).
template <ConfigOf<NoiseSigmas> C, class V>
void VisitFields(C& s, V& v) {
  v("pixel", s.pixel, Range(0.0, 1e3));
  v("position", s.position, Range(0.0, 1e3));
  v("attitude", s.attitude, Range(0.0, 0.5));
  v("gimbal", s.gimbal, Range(0.0, 0.5));
  v("focal", s.focal, Range(0.0, 1e4));
  v("focal_fraction", s.focal_fraction, Range(0.0, 0.5));
  v("principal", s.principal, Range(0.0, 1e3));
}

template <ConfigOf<TrackerConfig> C, class V>
void VisitFields(C& c, V& v) {
  v("accel_psd", c.accel_psd, Above(0.0, 1e4));
  v("init_velocity_sigma_mps", c.init_velocity_sigma_mps, Above(0.0, 1e3));
  v("max_coast_s", c.max_coast_s, Above(0.0, 60.0));
  v("max_position_sigma_m", c.max_position_sigma_m, Above(0.0, 1e5));
  v("gate_chi2", c.gate_chi2, Above(0.0, 1e6));
  v("max_consecutive_gated", c.max_consecutive_gated, Range(1, 1000));
  v("window_s", c.window_s, Above(0.0, 60.0));
  v("bias_memory_s", c.bias_memory_s, Range(0.0, 60.0));
}

template <ConfigOf<EstimatorConfig> C, class V>
void VisitFields(C& c, V& v) {
  v("min_ray_angle_deg", c.min_ray_angle_deg, Range(0.0, 90.0));
  v("max_condition_number", c.max_condition_number, Range(1.0, 1e15));
  v("min_depth", c.min_depth, Range(0.0, 1e6));
  v("sigma", c.sigma);
  v("max_record_age_s", c.max_record_age_s, Range(-1.0, 60.0));
  v("weighted_refinement", c.weighted_refinement);
  v("covariance_model", c.covariance_model);
  v("tracker", c.tracker);
}

// Throw datri::ConfigError naming the field (path prefix, e.g. "estimator.sigma.pixel").
void Validate(const NoiseSigmas& sigma, std::string_view path = "sigma");
void Validate(const EstimatorConfig& config, std::string_view path = "estimator");

}  // namespace datri::estimator
