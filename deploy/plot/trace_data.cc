#include "deploy/plot/trace_data.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "estimator/core/metrics.h"

namespace datri::plot {

namespace {

constexpr const char* kTraceWhat = "a datri-eval --trace or datri-launch --trace file";

std::string Axis(int k) { return std::string(1, "xyz"[k]); }

}  // namespace

bool IsTrace(const CsvTable& t) { return t.Has("est_error_m") && t.Has("target_x"); }

TraceColumns ReadTrace(const CsvTable& t) {
  TraceColumns c;
  while (t.Has("agent" + std::to_string(c.num_agents) + "_x")) ++c.num_agents;
  if (c.num_agents == 0)
    throw PlotError(t.name() + ": no column 'agent0_x' (is it " + kTraceWhat + "?)");
  c.episode = t.Column("episode", kTraceWhat);
  c.step = t.Column("step", kTraceWhat);
  c.t_s = t.Column("t_s", kTraceWhat);
  for (int k = 0; k < 3; ++k) {
    c.target[k] = t.Column("target_" + Axis(k), kTraceWhat);
    c.est[k] = t.Column("est_" + Axis(k), kTraceWhat);
    for (int a = 0; a < c.num_agents; ++a)
      c.agent[k].push_back(t.Column("agent" + std::to_string(a) + "_" + Axis(k), kTraceWhat));
  }
  for (int a = 0; a < c.num_agents; ++a)
    c.det_valid.push_back(t.Column("det" + std::to_string(a) + "_valid", kTraceWhat));
  c.est_valid = t.Column("est_valid", kTraceWhat);
  c.est_sqrt_trace_m = t.Column("est_sqrt_trace_m", kTraceWhat);
  c.est_error_m = t.Column("est_error_m", kTraceWhat);
  return c;
}

StepMeans MeansOfTrace(const TraceColumns& c) {
  int steps = 0;
  for (double s : c.step)
    if (std::isfinite(s)) steps = std::max(steps, static_cast<int>(s));
  StepMeans m;
  if (steps == 0) return m;
  estimator::TimestepProfile profile(steps);
  std::vector<double> dist_sum(steps, 0.0), t(steps, std::numeric_limits<double>::quiet_NaN());
  std::vector<int> dist_n(steps, 0);
  for (std::size_t r = 0; r < c.step.size(); ++r) {
    if (!std::isfinite(c.step[r]) || c.step[r] < 1) continue;
    const int k = static_cast<int>(c.step[r]) - 1;  // trace steps start at 1
    int detections = 0;
    for (int a = 0; a < c.num_agents; ++a) {
      detections += c.det_valid[a][r] > 0.5;
      double d2 = 0.0;
      for (int x = 0; x < 3; ++x) d2 += std::pow(c.agent[x][a][r] - c.target[x][r], 2);
      if (std::isfinite(d2)) {
        dist_sum[k] += std::sqrt(d2);
        ++dist_n[k];
      }
    }
    const bool valid = c.est_valid[r] > 0.5 && std::isfinite(c.est_error_m[r]);
    profile.Add(k, valid, detections >= 2, valid ? c.est_error_m[r] : 0.0,
                valid ? c.est_sqrt_trace_m[r] : 0.0);
    t[k] = c.t_s[r];
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < steps; ++k) {
    if (profile.EpisodesAt(k) == 0) continue;
    const bool valid = profile.ValidAt(k) > 0;
    m.t_s.push_back(t[k]);
    m.rmse_m.push_back(valid ? profile.RmseAt(k) : nan);
    m.sqrt_trace_m.push_back(valid ? profile.SqrtTraceAt(k) : nan);
    m.visibility_pct.push_back(profile.VisibilityPctAt(k));
    m.distance_m.push_back(dist_n[k] ? dist_sum[k] / dist_n[k] : nan);
  }
  return m;
}

}  // namespace datri::plot
