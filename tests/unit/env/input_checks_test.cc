// The node runtime's checks of received samples (idl/runtime/node_support.h: PlausibleStamp,
// HeldStamp, UnitQuaternion, Inspect) and of Episode messages (idl/runtime/episode_gate.h), by
// hand: every bound is written here from its definition (2 s on the wall clock, one step past
// the episode's last in lockstep, |norm - 1| <= 1e-3) and probed on both sides, and every rule of
// the gate is fed the message that breaks it and the one that follows it.
#include <cmath>
#include <cstdint>
#include <ostream>

#include <gtest/gtest.h>

#include "idl/runtime/episode_gate.h"
#include "idl/runtime/node_support.h"
#include "idl/runtime/rejections.h"
#include "idl/runtime/scenario.h"

namespace datri::runtime {

// Failure messages name the reason.
void PrintTo(RejectReason r, std::ostream* os) { *os << RejectReasonName(r); }

namespace {

constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kNow = 1'700'000'000 * kSecond;  // a wall-clock time

TEST(PlausibleStamp, WallClockAllowsTwoSecondsAhead) {
  Scenario s;
  EXPECT_TRUE(PlausibleStamp(s, kNow, kNow));
  EXPECT_TRUE(PlausibleStamp(s, 0, kNow));  // old is stale, not impossible
  EXPECT_TRUE(PlausibleStamp(s, kNow + 2 * kSecond, kNow));
  EXPECT_FALSE(PlausibleStamp(s, kNow + 2 * kSecond + 1, kNow));
  // The forged record of the issue: now + 1e6 s.
  EXPECT_FALSE(PlausibleStamp(s, kNow + 1'000'000 * kSecond, kNow));
  EXPECT_FALSE(PlausibleStamp(s, INT64_MAX, kNow));
  EXPECT_TRUE(PlausibleStamp(s, INT64_MIN, kNow));
}

TEST(PlausibleStamp, LockstepAllowsOneStepPastTheEpisode) {
  Scenario s;
  s.system.lockstep = true;
  s.env.dt_s = 0.1;
  s.env.episode_s = 2.0;  // 20 steps; one more is step 21, 2.1 s
  const std::int64_t bound = 2'100'000'000;
  EXPECT_TRUE(PlausibleStamp(s, bound, kNow));
  EXPECT_FALSE(PlausibleStamp(s, bound + 1'000'000, kNow));
  EXPECT_TRUE(PlausibleStamp(s, -kSecond, kNow));  // the pre-roll record
  // Lockstep stamps are simulated: a wall-clock stamp of now is far beyond any episode.
  EXPECT_FALSE(PlausibleStamp(s, kNow, kNow));
  // Episode messages carry wall stamps in lockstep too (the end's header).
  EXPECT_TRUE(PlausibleWallStamp(kNow, kNow));
  EXPECT_TRUE(PlausibleWallStamp(0, kNow));
}

TEST(HeldStamp, NeverAheadOfTheReceiverOnTheWallClock) {
  Scenario s;
  EXPECT_EQ(HeldStamp(s, kNow - 5, kNow), kNow - 5);
  EXPECT_EQ(HeldStamp(s, kNow + kSecond, kNow), kNow);  // within the tolerance: clamped
  s.system.lockstep = true;
  EXPECT_EQ(HeldStamp(s, 3 * kSecond, 0), 3 * kSecond);  // simulated: as it is
}

bus::AgentState StateWithQuaternion(double w, double x, double y, double z) {
  bus::AgentState m;
  m.q_WB = {w, x, y, z};
  m.header.gen_time_ns = kNow;
  return m;
}

TEST(UnitQuaternion, NormWithinOneThousandthOfOne) {
  const double c = std::cos(0.35), s = std::sin(0.35);
  EXPECT_TRUE(UnitQuaternion(StateWithQuaternion(1, 0, 0, 0)));
  EXPECT_TRUE(UnitQuaternion(StateWithQuaternion(c, 0, 0, s)));
  EXPECT_TRUE(UnitQuaternion(StateWithQuaternion(0.5, 0.5, 0.5, 0.5)));
  EXPECT_TRUE(UnitQuaternion(StateWithQuaternion(c * 1.0009, 0, 0, s * 1.0009)));
  EXPECT_FALSE(UnitQuaternion(StateWithQuaternion(c * 1.0011, 0, 0, s * 1.0011)));
  EXPECT_FALSE(UnitQuaternion(StateWithQuaternion(0.9985, 0, 0, 0)));
  EXPECT_FALSE(UnitQuaternion(StateWithQuaternion(0, 0, 0, 0)));  // passes Finite
  EXPECT_FALSE(UnitQuaternion(StateWithQuaternion(NAN, 0, 0, 0)));
}

TEST(Inspect, NamesTheFirstReasonInOrder) {
  Scenario s;
  bus::AgentState ok = StateWithQuaternion(1, 0, 0, 0);
  EXPECT_EQ(Inspect(s, ok, kNow), RejectReason::kNone);
  bus::AgentState zero_q = StateWithQuaternion(0, 0, 0, 0);
  EXPECT_EQ(Inspect(s, zero_q, kNow), RejectReason::kBadQuaternion);
  zero_q.header.gen_time_ns = kNow + 10 * kSecond;
  EXPECT_EQ(Inspect(s, zero_q, kNow), RejectReason::kFutureStamp);
  zero_q.p_W[1] = INFINITY;
  EXPECT_EQ(Inspect(s, zero_q, kNow), RejectReason::kNonFinite);
  bus::Detection d;
  d.header.gen_time_ns = kNow + 3 * kSecond;
  EXPECT_EQ(Inspect(s, d, kNow), RejectReason::kFutureStamp);
  bus::AgentState impostor = StateWithQuaternion(1, 0, 0, 0);
  impostor.agent_id = 1;  // sent by agent 0 (header.source_id 0) as agent 1
  EXPECT_EQ(Inspect(s, impostor, kNow), RejectReason::kForeignSource);
  impostor.p_W[0] = NAN;
  EXPECT_EQ(Inspect(s, impostor, kNow), RejectReason::kForeignSource) << "the identity comes first";
  impostor.header.source_id = 1;
  EXPECT_EQ(Inspect(s, impostor, kNow), RejectReason::kNonFinite);
  d.header.gen_time_ns = kNow;
  d.agent_id = 1;
  EXPECT_EQ(Inspect(s, d, kNow), RejectReason::kForeignSource);
  d.header.source_id = 1;
  EXPECT_EQ(Inspect(s, d, kNow), RejectReason::kNone);
  bus::TargetState t;
  t.header.gen_time_ns = kNow;
  EXPECT_EQ(Inspect(s, t, kNow), RejectReason::kForeignSource) << "source 0 is agent 0";
  t.header.source_id = runtime::kTargetNodeId;
  EXPECT_EQ(Inspect(s, t, kNow), RejectReason::kNone);
  t.v_W[2] = NAN;
  EXPECT_EQ(Inspect(s, t, kNow), RejectReason::kNonFinite);
  t.header.source_id = runtime::kTrainerNodeId;
  EXPECT_EQ(Inspect(s, t, kNow), RejectReason::kForeignSource) << "the identity comes first";
  // A TargetTrack (observation.use_track) comes from the estimator's node id.
  bus::TargetTrack track;
  track.header.gen_time_ns = kNow;
  track.header.source_id = runtime::kTargetNodeId;
  EXPECT_EQ(Inspect(s, track, kNow), RejectReason::kForeignSource);
  track.header.source_id = static_cast<std::uint32_t>(s.system.estimator_id);
  EXPECT_EQ(Inspect(s, track, kNow), RejectReason::kNone);
  track.cov[35] = NAN;
  EXPECT_EQ(Inspect(s, track, kNow), RejectReason::kNonFinite);
  track.cov[35] = 1.0;
  track.header.gen_time_ns = kNow + 3 * kSecond;
  EXPECT_EQ(Inspect(s, track, kNow), RejectReason::kFutureStamp);
}

TEST(RejectCounts, TotalAndBreakdownByName) {
  RejectCounts c;
  EXPECT_EQ(c.total(), 0u);
  EXPECT_TRUE(c.ByName().empty());
  c.Add(RejectReason::kFutureStamp);
  c.Add(RejectReason::kFutureStamp);
  c.Add(RejectReason::kForeignEpisode);
  EXPECT_EQ(c.total(), 3u);
  EXPECT_EQ(c[RejectReason::kFutureStamp], 2u);
  const std::map<std::string, std::uint64_t> want{{"foreign_episode", 1}, {"future_stamp", 2}};
  EXPECT_EQ(c.ByName(), want);
  EXPECT_EQ(c.Summary(), "foreign_episode 1, future_stamp 2");
}

// ---- EpisodeGate: a scenario of 3 episodes, 2 agents, seed 5, level 0.75.
Scenario GateScenario() {
  Scenario s;
  s.env.num_agents = 2;
  s.system.episodes = 3;
  s.system.seed = 5;
  s.system.curriculum_level = 0.75;
  return s;
}

class Gate : public ::testing::Test {
 protected:
  bus::Episode Start(std::uint32_t id) const {
    return EpisodeStartMsg(sc_, id, EpisodeSeed(sc_.system.seed, id), 300, id, 0.3);
  }
  static bus::Episode End(bus::Episode ep, std::uint32_t steps) {
    ep.phase = static_cast<std::uint8_t>(bus::EpisodePhase::kEnd);
    ep.steps = steps;
    return ep;
  }
  RejectReason Check(const bus::Episode& ep) { return gate_.Check(ep, ep.header.gen_time_ns); }

  const Scenario sc_ = GateScenario();
  EpisodeGate gate_{sc_};
};

TEST_F(Gate, FollowsTheTargetsSequence) {
  const bus::Episode s0 = Start(0);
  EXPECT_EQ(Check(s0), RejectReason::kNone);
  bus::Episode moved = s0;  // late readiness: the same episode, a later start
  moved.start_time_ns += kSecond / 5;
  EXPECT_EQ(Check(moved), RejectReason::kNone);
  EXPECT_EQ(Check(End(s0, 300)), RejectReason::kNone);
  EXPECT_EQ(Check(Start(1)), RejectReason::kNone);
  EXPECT_EQ(Check(End(Start(1), 120)), RejectReason::kNone);  // terminated early
  EXPECT_EQ(Check(Start(2)), RejectReason::kNone);
  EXPECT_EQ(Check(End(Start(2), 300)), RejectReason::kNone);
}

TEST_F(Gate, RefusesOtherSources) {
  bus::Episode s0 = Start(0);
  s0.header.source_id = 0;  // agent 0's id, the target's before ids were distinct
  EXPECT_EQ(Check(s0), RejectReason::kForeignEpisode);
  s0.header.source_id = static_cast<std::uint32_t>(sc_.system.estimator_id);
  EXPECT_EQ(Check(s0), RejectReason::kForeignEpisode);
  EXPECT_EQ(Check(Start(0)), RejectReason::kNone);  // refused ones left no trace
}

TEST_F(Gate, RefusesWhatTheScenarioDoesNotAnnounce) {
  bus::Episode e = Start(0);
  e.num_agents = 3;
  EXPECT_EQ(Check(e), RejectReason::kInconsistentEpisode);
  e = Start(0);
  e.seed += 1;
  EXPECT_EQ(Check(e), RejectReason::kInconsistentEpisode);
  e = Start(0);
  e.curriculum_level = 0.5;
  EXPECT_EQ(Check(e), RejectReason::kInconsistentEpisode);
  e = Start(0);
  e.phase = 2;
  EXPECT_EQ(Check(e), RejectReason::kInconsistentEpisode);
  EXPECT_EQ(Check(Start(3)), RejectReason::kInconsistentEpisode);  // episodes: 3
  e = Start(0);
  e.start_time_ns = e.header.gen_time_ns + 3 * kSecond;
  EXPECT_EQ(Check(e), RejectReason::kFutureStamp);
  e = Start(0);
  e.header.gen_time_ns += 10 * kSecond;
  EXPECT_EQ(gate_.Check(e, Start(0).header.gen_time_ns), RejectReason::kFutureStamp);
}

// The attack: a start of the last episode and its end, while episode 0 runs.
TEST_F(Gate, RefusesStartsAndEndsOutOfSequence) {
  const bus::Episode s0 = Start(0);
  EXPECT_EQ(Check(End(s0, 300)), RejectReason::kInconsistentEpisode);  // nothing open yet
  ASSERT_EQ(Check(s0), RejectReason::kNone);
  EXPECT_EQ(Check(Start(2)), RejectReason::kInconsistentEpisode);  // 0 is open
  EXPECT_EQ(Check(End(Start(2), 300)), RejectReason::kInconsistentEpisode);
  EXPECT_EQ(Check(Start(1)), RejectReason::kInconsistentEpisode);  // 0 is open
  bus::Episode longer = s0;  // a repeated start may move the start time only
  longer.steps = 400;
  EXPECT_EQ(Check(longer), RejectReason::kInconsistentEpisode);
  EXPECT_EQ(Check(End(s0, 301)), RejectReason::kInconsistentEpisode);  // more than planned
  ASSERT_EQ(Check(End(s0, 300)), RejectReason::kNone);
  EXPECT_EQ(Check(End(s0, 300)), RejectReason::kInconsistentEpisode);  // ended already
  EXPECT_EQ(Check(s0), RejectReason::kInconsistentEpisode);            // not greater
  EXPECT_EQ(Check(Start(2)), RejectReason::kInconsistentEpisode);      // 1 skipped
  EXPECT_EQ(Check(Start(1)), RejectReason::kNone);
}

}  // namespace
}  // namespace datri::runtime
