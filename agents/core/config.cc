#include <cmath>

#include "agents/core/config.h"
#include "agents/core/frames.h"

namespace datri::agents {

void Validate(const AgentConfig& c, std::string_view path) { ValidateFields(c, path); }

double FocalLength0Px(const CameraConfig& c) {
  // Asked for by every intrinsics computation (each record a receiver converts); a run has one
  // camera, so the last answer is kept per thread rather than calling tan again.
  thread_local int last_width = -1;
  thread_local double last_hfov = -1.0, last_f0 = 0.0;
  if (c.width_px != last_width || c.hfov_deg != last_hfov) {
    last_width = c.width_px;
    last_hfov = c.hfov_deg;
    last_f0 = 0.5 * c.width_px / std::tan(0.5 * DegToRad(c.hfov_deg));
  }
  return last_f0;
}
double PrincipalX(const CameraConfig& c) { return c.cx_px >= 0 ? c.cx_px : 0.5 * c.width_px; }
double PrincipalY(const CameraConfig& c) { return c.cy_px >= 0 ? c.cy_px : 0.5 * c.height_px; }

double DetectionRecall(const DetectionConfig& c, double box_px) {
  if (!(box_px >= c.min_box_px)) return 0.0;
  if (c.recall_slope_px <= 0.0) return c.recall_max;
  return c.recall_max / (1.0 + std::exp(-(box_px - c.recall_half_box_px) / c.recall_slope_px));
}

}  // namespace datri::agents
