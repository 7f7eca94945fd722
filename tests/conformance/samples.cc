#include "tests/conformance/samples.h"

namespace datri::bus::testing {
namespace {

// A value that depends on the index and the field number, with a fractional part that is not
// exactly representable in float (so a double->float slip would show).
double D(uint32_t i, int field) { return 1000.0 * i + field + 0.1234567890123 * (field + 1); }
float F(uint32_t i, int field) { return static_cast<float>(10.0 * i + field) + 0.375f; }

}  // namespace

Header MakeHeader(uint32_t i) {
  Header h;
  h.source_id = 100 + i;
  h.seq = 0x1'0000'0000ULL + i;          // above 32 bits
  h.gen_time_ns = 1'700'000'000'123'456'789LL + i;  // realistic wall clock
  return h;
}

AgentState MakeAgentState(uint32_t i) {
  AgentState m;
  m.header = MakeHeader(i);
  m.agent_id = i;
  m.episode_id = 7 + i;
  m.step = 300 + i;
  m.p_W = {D(i, 1), D(i, 2), -D(i, 3)};
  m.v_W = {D(i, 4), -D(i, 5), D(i, 6)};
  m.q_WB = {0.5, -0.5, 0.5, -0.5 - 1e-9 * i};
  m.omega_B = {D(i, 7), D(i, 8), D(i, 9)};
  m.pan = 0.25 + i;
  m.tilt = -0.75 - i;
  m.zoom = 2.5 + i;
  return m;
}

TargetState MakeTargetState(uint32_t i) {
  TargetState m;
  m.header = MakeHeader(i);
  m.episode_id = 9 + i;
  m.step = 11 + i;
  m.p_W = {D(i, 1), D(i, 2), D(i, 3)};
  m.v_W = {-D(i, 4), D(i, 5), -D(i, 6)};
  return m;
}

Detection MakeDetection(uint32_t i) {
  Detection m;
  m.header = MakeHeader(i);
  m.agent_id = i;
  m.episode_id = 3 + i;
  m.step = 44 + i;
  m.valid = (i % 2) == 0;
  m.u = 640.25 + i;
  m.v = 360.125 - i;
  m.w_px = 12.5;
  m.h_px = 13.75;
  m.p_WC = {D(i, 1), D(i, 2), D(i, 3)};
  for (int k = 0; k < 9; ++k) m.R_WC[k] = D(i, 10 + k) * 1e-4;
  m.fx = 1108.5 + i;
  m.fy = 1108.25 + i;
  m.cx = 640.5;
  m.cy = 359.5;
  return m;
}

TargetTrack MakeTargetTrack(uint32_t i) {
  TargetTrack m;
  m.header = MakeHeader(i);
  m.episode_id = 7 + i;
  m.step = 8 + i;
  m.valid = (i % 2) == 0;
  m.p_W = {D(i, 4), D(i, 5), D(i, 6)};
  m.v_W = {D(i, 7) * 1e-2, -D(i, 8) * 1e-2, D(i, 9) * 1e-3};
  for (int k = 0; k < 36; ++k) m.cov[k] = D(i, 40 + k) * 1e-4;
  m.newest_age_ns = 133'000'000 + i;
  m.applied = (1ULL << 33) + i;
  return m;
}

TargetEstimate MakeTargetEstimate(uint32_t i) {
  TargetEstimate m;
  m.header = MakeHeader(i);
  m.episode_id = 5 + i;
  m.step = 6 + i;
  m.valid = (i % 2) == 1;
  m.reason = static_cast<uint8_t>(EstimateReason::kIllConditioned);
  m.p_W = {D(i, 1), D(i, 2), D(i, 3)};
  for (int k = 0; k < 9; ++k) m.cov[k] = D(i, 20 + k) * 1e-3;
  m.sqrt_trace = 0.321 + i;
  m.aoi_ns = {33'000'000, 101'000'000 + i, -5, 1LL << 40};
  m.max_aoi_ns = 600'000'000 + i;
  m.stale = (i % 3) == 0;
  return m;
}

Episode MakeEpisode(uint32_t i) {
  Episode m;
  m.header = MakeHeader(i);
  m.episode_id = 12 + i;
  m.seed = 0xDEAD'BEEF'CAFE'0000ULL + i;
  m.curriculum_level = 0.625;
  m.start_time_ns = 1'700'000'001'000'000'000LL + i;
  m.phase = static_cast<uint8_t>(i % 2 == 0 ? EpisodePhase::kStart : EpisodePhase::kEnd);
  m.num_agents = 4;
  m.steps = 600;
  return m;
}

Transition MakeTransition(uint32_t i) {
  Transition m;
  m.header = MakeHeader(i);
  m.agent_id = i % 64;
  m.episode_id = 2 + i;
  m.step = i;
  for (int k = 0; k < 48; ++k) m.obs.push_back(F(i, k));
  for (int k = 0; k < 7; ++k) m.action[k] = -1.0f + 0.25f * k;
  for (int k = 0; k < 7; ++k) m.base_action[k] = 0.5f - 0.125f * k - 0.01f * i;
  m.log_prob = -3.5f - i;
  m.reward = 0.125f * i;
  m.terminated = (i % 3) == 0;
  m.truncated = (i % 3) == 1;
  m.policy_version = 1000 + i;
  for (int k = 0; k < 80; ++k) m.global_state.push_back(-F(i, k));
  return m;
}

PolicyWeights MakePolicyWeights(uint32_t i, std::size_t floats) {
  PolicyWeights m;
  m.header = MakeHeader(i);
  m.version = 10 + i;
  m.config_hash = "sha256:0123456789abcdef-" + std::to_string(i);
  const std::size_t rows = 16;
  const std::size_t big = floats > 2 * rows ? floats - 2 * rows : 0;
  Tensor a{"gru.weight_ih", {static_cast<int32_t>(rows), static_cast<int32_t>(big / rows)}, {}};
  for (std::size_t k = 0; k < rows * (big / rows); ++k) {
    a.data.push_back(static_cast<float>(k % 9973) * 1e-3f + static_cast<float>(i));
  }
  Tensor b{"head.bias", {static_cast<int32_t>(2 * rows)}, {}};
  for (std::size_t k = 0; k < 2 * rows; ++k) b.data.push_back(-static_cast<float>(k) - 0.5f);
  Tensor c{"empty", {0}, {}};
  m.tensors = {a, b, c};
  return m;
}

StepDone MakeStepDone(uint32_t i) {
  StepDone m;
  m.header = MakeHeader(i);
  m.episode_id = 7 + i;
  m.step = 300 + i;
  m.dst_id = i % 5;
  m.released = 2 + i;
  return m;
}

ObserverReady MakeObserverReady(uint32_t i) {
  ObserverReady m;
  m.header = MakeHeader(i);
  m.observer_id = 1000 + i;
  m.writers_matched = 3 * i + 1;
  return m;
}

ChannelStats MakeChannelStats(uint32_t i) {
  ChannelStats m;
  m.header = MakeHeader(i);
  m.link = "agent_state:" + std::to_string(i) + "->" + std::to_string(i + 1);
  m.src_id = i;
  m.dst_id = i + 1;
  m.sent = 1000 + i;
  m.dropped = 100 + i;
  m.delivered = 900;
  m.latency_p50_ns = 100'000'000;
  m.latency_p99_ns = 170'000'000 + i;
  m.mean_aoi_ns = 123'456'789;
  return m;
}

LinkAgentState MakeLinkAgentState(uint32_t i) {
  LinkAgentState m;
  m.state = MakeAgentState(i);
  m.dst_id = i + 3;
  m.src_id = m.state.agent_id;
  m.release_time_ns = m.state.header.gen_time_ns + 95'000'000;
  return m;
}

LinkDetection MakeLinkDetection(uint32_t i) {
  LinkDetection m;
  m.detection = MakeDetection(i);
  m.dst_id = i + 2;
  m.src_id = m.detection.agent_id;
  m.release_time_ns = m.detection.header.gen_time_ns + 120'000'000;
  return m;
}

}  // namespace datri::bus::testing
