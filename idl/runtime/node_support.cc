#include "agents/core/base/cli.h"
#include "idl/runtime/node_support.h"

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <cmath>
#include <iostream>
#include <thread>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "agents/core/base/config_error.h"

#include "agents/core/frames.h"
#include "agents/world/seeds.h"
#include "agents/world/spawn.h"

namespace datri::runtime {

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }
}  // namespace

void InstallStopHandler() {
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
}
bool StopRequested() { return g_stop.load(); }
void RequestStop() { g_stop.store(true); }

bool SleepUntil(std::chrono::steady_clock::time_point t) {
  while (!StopRequested()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= t) return true;
    std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(t - now, std::chrono::milliseconds(50)));
  }
  return false;
}

std::int64_t StampNs(const Scenario& s, std::uint32_t step) {
  return s.system.lockstep ? StepNs(s.env, step) : WallNowNs();
}

double HeldAoiS(const Scenario& s, const SimClock& clock, std::uint32_t step, std::int64_t now_ns,
                std::int64_t gen_ns, std::uint32_t gen_step) {
  if (!s.system.lockstep) return AoiS(now_ns, gen_ns, clock.scale);
  const bool pre_roll = gen_ns < clock.start_ns;
  return world::AoiAt(world::StepTimeS(s.env, static_cast<int>(step)),
                      world::RecordGenTimeS(s.env, static_cast<int>(gen_step), pre_roll));
}

bool WaitLockstep(const Scenario& s, const std::function<bool()>& done,
                  const std::function<void()>& wait, const std::string& what) {
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(s.system.settle_s * 6 + 30);
  while (!done()) {
    if (StopRequested()) return false;
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error("lockstep: timed out waiting for " + what);
    wait();
  }
  return true;
}

world::CurriculumLevels PinnedLevels(double level) {
  world::CurriculumLevels l{};
  l.fill(level);
  return l;
}

bus::Episode EpisodeStartMsg(const Scenario& s, std::uint32_t id, std::uint64_t seed,
                             std::uint32_t steps, std::uint64_t seq, double lead_s) {
  bus::Episode ep;
  ep.header = {kTargetNodeId, seq, WallNowNs()};
  ep.episode_id = id;
  ep.seed = seed;
  ep.curriculum_level = s.system.curriculum_level;
  ep.phase = static_cast<std::uint8_t>(bus::EpisodePhase::kStart);
  ep.num_agents = static_cast<std::uint32_t>(s.env.num_agents);
  ep.steps = steps;
  ep.start_time_ns = ep.header.gen_time_ns + static_cast<std::int64_t>(lead_s * 1e9);
  return ep;
}

void SpawnFromSeed(const world::EnvConfig& env, std::uint64_t seed, double level,
                   target::TargetMotion& target, agents::AgentState* agents,
                   agents::DynamicsParams* dynamics) {
  Rng rng = world::SpawnRng(seed);
  world::SpawnEpisode(env, PinnedLevels(level), rng, target, agents, dynamics);
}

std::unique_ptr<bus::Bus> MakeNodeBus(const Scenario& s, const std::string& process) {
  bus::BusOptions base;
  base.backend = bus::ParseBackend(s.DdsFor(process));
  base.domain_id = static_cast<std::uint32_t>(s.system.domain_id);
  base.reliable_all = s.system.lockstep;
  base.security.enabled = s.system.security.enabled;
  base.security.dir = s.SecurityDirPath();
  bus::BusOptions o = bus::BusOptionsFromEnv(base);
  // After the environment: every process has its own certificate, whatever the environment says.
  o.security.identity = process;
  if (o.backend == bus::Backend::kInproc)
    throw ConfigError("DATRI_DDS", "inproc cannot cross processes; use fastdds or cyclonedds");
  // Validation saw the scenario alone; the environment may turn security on, or change the
  // domain or (DATRI_DDS: one for all) the vendors.
  if (o.security.enabled) {
    SystemConfig effective = s.system;
    effective.domain_id = static_cast<int>(o.domain_id);
    if (std::getenv("DATRI_DDS") != nullptr) effective.dds_override.clear();
    CheckSecuredSystem(s.system.security.enabled ? "system.security.enabled" : "DATRI_DDS_SECURITY",
                       true, effective);
  }
  if (o.security.enabled && o.security.dir.empty())
    throw ConfigError("system.security.dir",
                      "DDS Security is on but no folder of certificates is given (here or in "
                      "DATRI_DDS_SECURITY_DIR; deploy/security/make-certs.sh makes one)");
  spdlog::info("{}: DDS {} domain {}{}", process, bus::BackendName(o.backend), o.domain_id,
               o.security.enabled ? ", DDS Security as " + process : std::string());
  return bus::MakeBus(o);
}

std::unique_ptr<bus::Bus> MakeInProcessBus(const Scenario& s) {
  bus::BusOptions o;
  o.backend = bus::Backend::kInproc;
  o.domain_id = static_cast<std::uint32_t>(s.system.domain_id);
  o.reliable_all = s.system.lockstep;
  return bus::MakeBus(o);
}

bus::AgentState AgentStateMsg(const agents::AgentState& s) {
  bus::AgentState m;
  for (int k = 0; k < 3; ++k) {
    m.p_W[k] = s.p_W[k];
    m.v_W[k] = s.v_W[k];
    m.omega_B[k] = s.omega_B[k];
  }
  m.q_WB = {s.q_WB.w(), s.q_WB.x(), s.q_WB.y(), s.q_WB.z()};
  m.pan = s.pan;
  m.tilt = s.tilt;
  m.zoom = s.zoom;
  return m;
}

agents::AgentState AgentStateFromMsg(const bus::AgentState& m) {
  agents::AgentState s;
  s.p_W = {m.p_W[0], m.p_W[1], m.p_W[2]};
  s.v_W = {m.v_W[0], m.v_W[1], m.v_W[2]};
  s.q_WB = Eigen::Quaterniond(m.q_WB[0], m.q_WB[1], m.q_WB[2], m.q_WB[3]);
  s.omega_B = {m.omega_B[0], m.omega_B[1], m.omega_B[2]};
  s.pan = m.pan;
  s.tilt = m.tilt;
  s.zoom = m.zoom;
  return s;
}

bus::Detection DetectionMsg(const agents::Detection& d, const agents::CameraPose& pose,
                            const agents::Intrinsics& intr) {
  bus::Detection m;
  m.valid = d.valid;
  m.u = d.u;
  m.v = d.v;
  m.w_px = d.w_px;
  m.h_px = d.h_px;
  for (int k = 0; k < 3; ++k) m.p_WC[k] = pose.p_WC[k];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.R_WC[r * 3 + c] = pose.R_WC(r, c);
  m.fx = intr.fx;
  m.fy = intr.fy;
  m.cx = intr.cx;
  m.cy = intr.cy;
  return m;
}

agents::AgentRecord RecordFromMessages(const bus::AgentState& s, const bus::Detection& d) {
  // Same fields as agents::MakeRecord(state, detection).
  agents::AgentRecord r;
  for (int k = 0; k < 3; ++k) {
    r.p_W[k] = s.p_W[k];
    r.v_W[k] = s.v_W[k];
  }
  r.yaw = agents::YawFromQuat(Eigen::Quaterniond(s.q_WB[0], s.q_WB[1], s.q_WB[2], s.q_WB[3]));
  r.yaw_rate = s.omega_B[2];
  r.pan = s.pan;
  r.tilt = s.tilt;
  r.zoom = s.zoom;
  r.det_valid = d.valid ? 1.0 : 0.0;
  r.u = d.valid ? d.u : 0.0;
  r.v = d.valid ? d.v : 0.0;
  r.box_px = d.valid ? d.w_px : 0.0;
  return r;
}

void WriteRecord(const agents::AgentRecord& r, const agents::CameraConfig& camera,
                 bus::AgentState& s, bus::Detection& d) {
  for (int k = 0; k < 3; ++k) {
    s.p_W[k] = r.p_W[k];
    s.v_W[k] = r.v_W[k];
    d.p_WC[k] = r.p_W[k];
  }
  const Eigen::Quaterniond q = agents::QuatFromYaw(r.yaw);
  s.q_WB = {q.w(), q.x(), q.y(), q.z()};
  s.omega_B = {0.0, 0.0, r.yaw_rate};
  s.pan = r.pan;
  s.tilt = r.tilt;
  s.zoom = r.zoom;
  const Eigen::Matrix3d R = agents::RWCFromYawPanTilt(r.yaw, r.pan, r.tilt);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) d.R_WC[a * 3 + b] = R(a, b);
  const agents::Intrinsics k = agents::IntrinsicsAtZoom(camera, r.zoom);
  d.fx = k.fx;
  d.fy = k.fy;
  d.cx = k.cx;
  d.cy = k.cy;
  d.valid = r.det_valid > 0.5;
  d.u = r.u;
  d.v = r.v;
  d.w_px = d.h_px = r.box_px;
}

namespace {
template <class A>
bool AllFinite(const A& a) {
  for (double x : a)
    if (!std::isfinite(x)) return false;
  return true;
}
}  // namespace

// zoom > 0, not >= 1: the noisy path's records (channel links) carry an estimated zoom, and at
// the physical minimum of 1 its noise puts half of them below 1; they are valid observations.
bool Finite(const bus::AgentState& m) {
  return AllFinite(m.p_W) && AllFinite(m.v_W) && AllFinite(m.q_WB) && AllFinite(m.omega_B) &&
         std::isfinite(m.pan) && std::isfinite(m.tilt) && std::isfinite(m.zoom) && m.zoom > 0.0;
}
bool Finite(const bus::Detection& m) {
  return AllFinite(m.p_WC) && AllFinite(m.R_WC) && std::isfinite(m.u) && std::isfinite(m.v) &&
         std::isfinite(m.w_px) && std::isfinite(m.h_px) && std::isfinite(m.fx) &&
         std::isfinite(m.fy) && std::isfinite(m.cx) && std::isfinite(m.cy);
}
bool Finite(const bus::TargetState& m) { return AllFinite(m.p_W) && AllFinite(m.v_W); }
bool Finite(const bus::TargetTrack& m) {
  return AllFinite(m.p_W) && AllFinite(m.v_W) && AllFinite(m.cov);
}

bool PlausibleWallStamp(std::int64_t stamp_ns, std::int64_t now_ns) {
  return stamp_ns <= now_ns || stamp_ns - now_ns <= kFutureStampToleranceNs;
}

bool PlausibleStamp(const Scenario& s, std::int64_t gen_ns, std::int64_t now_ns) {
  if (!s.system.lockstep) return PlausibleWallStamp(gen_ns, now_ns);
  return gen_ns <= StepNs(s.env, s.env.EpisodeSteps() + kFutureStampSteps);
}

std::int64_t HeldStamp(const Scenario& s, std::int64_t gen_ns, std::int64_t now_ns) {
  return s.system.lockstep ? gen_ns : std::min(gen_ns, now_ns);
}

bool UnitQuaternion(const bus::AgentState& m) {
  double n2 = 0.0;
  for (double x : m.q_WB) n2 += x * x;
  return std::abs(std::sqrt(n2) - 1.0) <= kQuaternionNormTolerance;
}

RejectReason Inspect(const Scenario& s, const bus::AgentState& m, std::int64_t now_ns) {
  if (m.header.source_id != m.agent_id) return RejectReason::kForeignSource;
  if (!Finite(m)) return RejectReason::kNonFinite;
  if (!PlausibleStamp(s, m.header.gen_time_ns, now_ns)) return RejectReason::kFutureStamp;
  if (!UnitQuaternion(m)) return RejectReason::kBadQuaternion;
  return RejectReason::kNone;
}
RejectReason Inspect(const Scenario& s, const bus::Detection& m, std::int64_t now_ns) {
  if (m.header.source_id != m.agent_id) return RejectReason::kForeignSource;
  if (!Finite(m)) return RejectReason::kNonFinite;
  if (!PlausibleStamp(s, m.header.gen_time_ns, now_ns)) return RejectReason::kFutureStamp;
  return RejectReason::kNone;
}
RejectReason Inspect(const Scenario& s, const bus::TargetState& m, std::int64_t now_ns) {
  if (m.header.source_id != kTargetNodeId) return RejectReason::kForeignSource;
  if (!Finite(m)) return RejectReason::kNonFinite;
  if (!PlausibleStamp(s, m.header.gen_time_ns, now_ns)) return RejectReason::kFutureStamp;
  return RejectReason::kNone;
}

RejectReason Inspect(const Scenario& s, const bus::TargetTrack& m, std::int64_t now_ns) {
  if (m.header.source_id != static_cast<std::uint32_t>(s.system.estimator_id))
    return RejectReason::kForeignSource;
  if (!Finite(m)) return RejectReason::kNonFinite;
  if (!PlausibleStamp(s, m.header.gen_time_ns, now_ns)) return RejectReason::kFutureStamp;
  return RejectReason::kNone;
}

void AddNodeOptions(CLI::App& app, NodeArgs& args) {
  app.add_option("-c,--config", args.scenario, "scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--set", args.overrides, "override a scenario field: key.path=value (repeatable)");
  app.add_option("--log-level", args.log_level, "trace|debug|info|warn|error|critical|off")
      ->check(CLI::IsMember(LogLevelNames()));
  app.add_flag("--resume", args.resume,
               "rejoin a running run after a crash of this process: continue the results it "
               "wrote to system.output (datri-launch passes it when it restarts a process)");
}

int RunNode(int argc, char** argv, CLI::App& app, const NodeArgs& args,
            const std::function<int()>& body) {
  DATRI_PARSE_COMMAND_LINE(app, argc, argv);
  try {
    spdlog::set_default_logger(spdlog::stderr_color_mt(app.get_name()));
    spdlog::set_level(spdlog::level::from_str(args.log_level));
    spdlog::set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
    InstallStopHandler();
    return body();
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace datri::runtime
