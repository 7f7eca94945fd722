// What every datri process shares: the scenario and bus setup, the wall/simulated clock mapping,
// conversions between wire messages and core structs, input checks and the main() wrapper.
#pragma once

#include <atomic>
#include <cmath>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "agents/core/agent_state.h"
#include "agents/core/camera.h"
#include "agents/core/detection.h"
#include "agents/core/dynamics.h"
#include "agents/core/record.h"
#include "idl/runtime/rejections.h"
#include "idl/runtime/scenario.h"
#include "idl/bus.h"
#include "target/core/target_motion.h"
#include "agents/world/curriculum.h"
#include "agents/world/perception.h"

namespace datri::runtime {

// ---- Clocks (see scenario.h: simulated time = wall time since the episode start x time_scale).
inline std::int64_t WallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct SimClock {
  std::int64_t start_ns = 0;  // episode start, wall clock
  double scale = 1.0;         // time_scale
  double Sim(std::int64_t wall_ns) const { return (wall_ns - start_ns) * 1e-9 * scale; }
  std::int64_t Wall(double sim_s) const {
    return start_ns + static_cast<std::int64_t>(sim_s / scale * 1e9);
  }
  double Now() const { return Sim(WallNowNs()); }
};

// AoI in simulated seconds of a record generated at gen_ns, seen at now_ns.
inline double AoiS(std::int64_t now_ns, std::int64_t gen_ns, double scale) {
  const double a = (now_ns - gen_ns) * 1e-9 * scale;
  return a > 0.0 ? a : 0.0;
}

// ---- Lockstep (system.lockstep): every message of step k is stamped with the step's simulated
// time in ns from the episode start (StepNs), and AoI comes from the steps exactly as in the
// vectorized simulator (world::StepTimeS, world::RecordGenTimeS).
inline std::int64_t StepNs(const world::EnvConfig& env, std::int64_t step) {
  return std::llround(world::StepTimeS(env, static_cast<int>(step)) * 1e9);
}
// The step whose StepNs a lockstep stamp is (the inverse of StepNs; a release stamp names the
// step it was released at).
inline std::uint32_t StepOfStamp(const world::EnvConfig& env, std::int64_t stamp_ns) {
  return static_cast<std::uint32_t>(std::llround(static_cast<double>(stamp_ns) * 1e-9 / env.dt_s));
}
// The generation stamp of a message of `step`: StepNs in lockstep, else the wall clock.
std::int64_t StampNs(const Scenario& s, std::uint32_t step);
// AoI [simulated s] at step `step` (receiver wall time now_ns) of a held record of generation
// stamp gen_ns and step gen_step; a record stamped before the episode start is the pre-roll.
double HeldAoiS(const Scenario& s, const SimClock& clock, std::uint32_t step, std::int64_t now_ns,
                std::int64_t gen_ns, std::uint32_t gen_step);
// Lockstep: polls `done` (calling `wait_ms` in between) until it holds; throws
// std::runtime_error naming `what` after the scenario's idle timeout or returns false on a stop
// request.
bool WaitLockstep(const Scenario& s, const std::function<bool()>& done,
                  const std::function<void()>& wait, const std::string& what);

// Sleeps until a steady-clock deadline or a stop request (returns false on stop).
bool SleepUntil(std::chrono::steady_clock::time_point t);

// ---- Stop handling: SIGINT/SIGTERM set a flag the node loops poll.
void InstallStopHandler();
bool StopRequested();
// Sets the flag as a signal would: stops every node of this process (the in-process mode).
void RequestStop();

// ---- Curriculum and spawn.
world::CurriculumLevels PinnedLevels(double level);
// Initial conditions of an episode from its seed (identical in every process).
void SpawnFromSeed(const world::EnvConfig& env, std::uint64_t seed, double level,
                   target::TargetMotion& target, agents::AgentState* agents,
                   agents::DynamicsParams* dynamics);

// The EpisodeStart message of episode id (the target's; datri-channel-load plays the target):
// seed, level and agent count of the scenario, the start lead_s after now, so that every process
// has set the episode up by then.
bus::Episode EpisodeStartMsg(const Scenario& s, std::uint32_t id, std::uint64_t seed,
                             std::uint32_t steps, std::uint64_t seq, double lead_s);

// ---- Bus.
// The bus of one process: vendor from the scenario (per-process override), domain from the
// scenario, then DATRI_DDS / DATRI_DDS_DOMAIN / ... from the environment take precedence.
std::unique_ptr<bus::Bus> MakeNodeBus(const Scenario& s, const std::string& process);
// The bus of one node run as a thread (datri-launch --dds inproc): the in-process backend on the
// scenario's domain, every topic reliable in lockstep as over DDS.
std::unique_ptr<bus::Bus> MakeInProcessBus(const Scenario& s);

// ---- Conversions.
bus::AgentState AgentStateMsg(const agents::AgentState& s);
agents::AgentState AgentStateFromMsg(const bus::AgentState& m);
bus::Detection DetectionMsg(const agents::Detection& d, const agents::CameraPose& pose,
                            const agents::Intrinsics& intr);
// The shared record of a state and a detection message (the inverse of WriteRecord).
agents::AgentRecord RecordFromMessages(const bus::AgentState& s, const bus::Detection& d);
// Writes a (noisy) record back into the fields of the messages (headers untouched).
void WriteRecord(const agents::AgentRecord& r, const agents::CameraConfig& camera,
                 bus::AgentState& s, bus::Detection& d);

// ---- Node ids (Header.source_id): agents their agent_id (< 64, the bus's limit), the
// estimator system.estimator_id ([64, 2^31)), the target this one, above every estimator id, so
// that only the target's Episode messages carry it.
inline constexpr std::uint32_t kTargetNodeId = 0x80000000u;
// Header.source_id of datri-trainer (PolicyWeights), next to the target's: outside the ids of
// agents and estimators.
inline constexpr std::uint32_t kTrainerNodeId = 0x80000001u;

// ---- Input checks (bad messages are rejected and counted by the nodes).
bool Finite(const bus::AgentState& m);
bool Finite(const bus::Detection& m);
bool Finite(const bus::TargetState& m);
bool Finite(const bus::TargetTrack& m);

// How far a wall-clock stamp may lie beyond the receiver's clock: the offset between hosts
// (milliseconds under NTP, more for a badly synchronised one). A later stamp cannot have been
// generated yet; taken, it would make the receiver's AoI negative and outrank every genuine
// record generated before it (sample-and-hold keeps the newest generation).
inline constexpr std::int64_t kFutureStampToleranceNs = 2'000'000'000;
// Lockstep stamps are simulated (StepNs): none of an episode lies beyond its last step by more
// than this many steps.
inline constexpr int kFutureStampSteps = 1;
// A generation stamp that can have been made by now (receiver wall clock now_ns): within
// kFutureStampToleranceNs of it, or in lockstep within kFutureStampSteps of the episode's span.
bool PlausibleStamp(const Scenario& s, std::int64_t gen_ns, std::int64_t now_ns);
// The same for a stamp on the wall clock in lockstep too (Episode messages).
bool PlausibleWallStamp(std::int64_t stamp_ns, std::int64_t now_ns);

// Off lockstep: `ep` started more than 1 s before a process that started at started_ns (a
// restart; Episode is transient-local, so its history reaches a late joiner). Such an episode
// is not joined: its remainder would be scored or trained on as if it were whole.
inline bool JoinedUnderWay(const Scenario& s, const bus::Episode& ep, std::int64_t started_ns) {
  return !s.system.lockstep && ep.start_time_ns + 1'000'000'000 < started_ns;
}

// |norm(q) - 1| above this is no attitude (every sender writes a normalised quaternion).
inline constexpr double kQuaternionNormTolerance = 1e-3;
bool UnitQuaternion(const bus::AgentState& m);

// The generation stamp a receiver holds a record under: on the wall clock no later than its own
// clock now_ns (a stamp within the tolerance of PlausibleStamp ahead of it is clamped), so that
// AoI is never negative; lockstep stamps as they are.
std::int64_t HeldStamp(const Scenario& s, std::int64_t gen_ns, std::int64_t now_ns);

// Why a received sample cannot be used (kNone: it can), checked in this order: a non-finite
// value (Finite), a generation stamp from the future (PlausibleStamp), for an AgentState a q_WB
// that is not a unit quaternion. The sender's identity comes first: a TargetState must come from
// the target (kTargetNodeId), an AgentState or Detection from the agent it describes
// (header.source_id == agent_id; the channel forwards the original header), a TargetTrack from
// the estimator (system.estimator_id). Ids and episodes are the node's to check.
RejectReason Inspect(const Scenario& s, const bus::AgentState& m, std::int64_t now_ns);
RejectReason Inspect(const Scenario& s, const bus::Detection& m, std::int64_t now_ns);
RejectReason Inspect(const Scenario& s, const bus::TargetState& m, std::int64_t now_ns);
RejectReason Inspect(const Scenario& s, const bus::TargetTrack& m, std::int64_t now_ns);

// ---- main() support.
struct NodeArgs {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string log_level = "info";
  // --resume: this process crashed out of a run that goes on; it continues the results it
  // wrote to system.output instead of starting them over (what each node keeps: its header).
  bool resume = false;
};
void AddNodeOptions(CLI::App& app, NodeArgs& args);
// Parses, sets up logging, runs body; exceptions become a message and exit code 1.
int RunNode(int argc, char** argv, CLI::App& app, const NodeArgs& args,
            const std::function<int()>& body);

}  // namespace datri::runtime
