#include "agents/world/trace.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace datri::world {

namespace {
std::string D(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}
std::string F(float x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", static_cast<double>(x));
  return buf;
}
}  // namespace

void WriteTraceHeader(std::ostream& out, int n) {
  out << "episode,step,t_s,target_x,target_y,target_z";
  for (int i = 0; i < n; ++i) {
    const std::string a = std::to_string(i);
    out << ",agent" << a << "_x,agent" << a << "_y,agent" << a << "_z,det" << a << "_valid,det"
        << a << "_u,det" << a << "_v,est_aoi" << a << "_ns,est_gen" << a << "_step";
  }
  out << ",est_valid,est_x,est_y,est_z,est_sqrt_trace_m,est_error_m";
  out << ",track_valid,track_x,track_y,track_z,track_vx,track_vy,track_vz,track_sqrt_trace_m,"
         "track_error_m";
  for (int i = 0; i < n; ++i) out << ",reward" << i;
  out << ",terminated,truncated\n";
}

void WriteTraceRow(std::ostream& out, const TraceRow& r, int n, double dt_s) {
  out << r.episode << ',' << r.step << ',' << D(r.t_s);
  for (int k = 0; k < 3; ++k) out << ',' << D(r.p_WT[k]);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) out << ',' << D(r.p_agents[i][k]);
    out << ',' << (r.det_valid[i] ? 1 : 0);
    if (r.det_valid[i]) out << ',' << D(r.det_u[i]) << ',' << D(r.det_v[i]);
    else out << ",,";
    out << ',' << r.est_aoi_ns[i] << ',';
    if (r.est_aoi_ns[i] >= 0)
      out << std::llround((r.t_s - static_cast<double>(r.est_aoi_ns[i]) * 1e-9) / dt_s);
  }
  out << ',' << (r.est_valid ? 1 : 0);
  if (r.est_valid) {
    for (int k = 0; k < 3; ++k) out << ',' << D(r.p_est[k]);
    out << ',' << D(r.est_sqrt_trace_m) << ',' << D(r.est_error_m);
  } else {
    out << ",,,,,";
  }
  out << ',' << (r.track_valid ? 1 : 0);
  if (r.track_valid) {
    for (int k = 0; k < 3; ++k) out << ',' << D(r.p_track[k]);
    for (int k = 0; k < 3; ++k) out << ',' << D(r.v_track[k]);
    out << ',' << D(r.track_sqrt_trace_m) << ',' << D(r.track_error_m);
  } else {
    out << ",,,,,,,,";
  }
  for (int i = 0; i < n; ++i) {
    out << ',';
    if (r.has_reward) out << F(r.reward[i]);
  }
  out << ',' << (r.terminated ? 1 : 0) << ',' << (r.truncated ? 1 : 0) << '\n';
}

}  // namespace datri::world
