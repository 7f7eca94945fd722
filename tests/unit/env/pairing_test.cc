// The pairing of an agent's state and detection (idl/runtime/pairing.h), by hand: the halves
// pair in either arrival order, only with the partner of the same (agent, step, generation
// time), in that order, and a half whose partner does not come is dropped, and counted, once
// the newest step seen is more than kPairWindowSteps ahead of it.
#include <gtest/gtest.h>

#include <cstdint>
#include <tuple>
#include <vector>

#include "idl/runtime/pairing.h"

namespace datri::runtime {
namespace {

bus::AgentState State(std::uint32_t agent, std::uint32_t step, std::int64_t gen_ns) {
  bus::AgentState s;
  s.agent_id = agent;
  s.step = step;
  s.header.gen_time_ns = gen_ns;
  return s;
}

bus::Detection Det(std::uint32_t agent, std::uint32_t step, std::int64_t gen_ns) {
  bus::Detection d;
  d.agent_id = agent;
  d.step = step;
  d.header.gen_time_ns = gen_ns;
  return d;
}

using Pair = std::tuple<std::uint32_t, std::uint32_t, std::int64_t>;

// Drains p and returns the pairs it gave, after checking that both halves agree.
std::vector<Pair> Drain(RecordPairing& p) {
  std::vector<Pair> out;
  p.Drain([&](const bus::AgentState& s, const bus::Detection& d) {
    EXPECT_EQ(s.agent_id, d.agent_id);
    EXPECT_EQ(s.step, d.step);
    EXPECT_EQ(s.header.gen_time_ns, d.header.gen_time_ns);
    out.emplace_back(s.agent_id, s.step, s.header.gen_time_ns);
  });
  return out;
}

TEST(RecordPairing, PairsInEitherArrivalOrderSortedByAgentStepAndGeneration) {
  RecordPairing p;
  p.Add(Det(1, 3, 300));    // detection first
  p.Add(State(0, 4, 400));  // state first
  p.Add(State(1, 3, 300));
  p.Add(Det(0, 4, 400));
  p.Add(State(0, 2, 200));  // no partner yet
  EXPECT_EQ(Drain(p), (std::vector<Pair>{{0, 4, 400}, {1, 3, 300}}));
  EXPECT_TRUE(Drain(p).empty());  // a drained pair is forgotten
  p.Add(Det(0, 2, 200));          // the partner of the held half, later
  EXPECT_EQ(Drain(p), (std::vector<Pair>{{0, 2, 200}}));
  EXPECT_EQ(p.dropped(), 0u);
}

TEST(RecordPairing, ThePreRollCopyOfStepZeroPairsOnlyWithItsOwnHalf) {
  RecordPairing p;
  const std::int64_t pre_roll = -500, start = 0;
  p.Add(State(2, 0, pre_roll));
  p.Add(Det(2, 0, start));  // same agent and step, another generation time: no pair
  EXPECT_TRUE(Drain(p).empty());
  p.Add(State(2, 0, start));
  p.Add(Det(2, 0, pre_roll));
  EXPECT_EQ(Drain(p), (std::vector<Pair>{{2, 0, pre_roll}, {2, 0, start}}));
}

TEST(RecordPairing, AnUnpairedHalfIsDroppedJustOutsideTheWindow) {
  RecordPairing p;
  p.Add(State(0, 10, 1));
  p.Add(Det(1, 10, 2));
  // Newest step exactly kPairWindowSteps ahead: both halves are still inside the window.
  p.Add(State(3, 10 + kPairWindowSteps, 3));
  Drain(p);
  EXPECT_EQ(p.dropped(), 0u);
  // One step further: the two halves of step 10 fall out (the state of step 70 stays).
  p.Add(Det(3, 11 + kPairWindowSteps, 4));
  Drain(p);
  EXPECT_EQ(p.dropped(), 2u);
  // Their partners now come too late to pair.
  p.Add(Det(0, 10, 1));
  p.Add(State(1, 10, 2));
  EXPECT_TRUE(Drain(p).empty());
  EXPECT_EQ(p.dropped(), 4u);
  // The half of step 70 is still there and pairs.
  p.Add(Det(3, 10 + kPairWindowSteps, 3));
  EXPECT_EQ(Drain(p), (std::vector<Pair>{{3, 10 + kPairWindowSteps, 3}}));
}

TEST(RecordPairing, ClearStartsTheWindowAgainForTheNextEpisode) {
  RecordPairing p;
  p.Add(State(0, 500, 1));
  Drain(p);
  p.Clear();
  // Without the reset of the newest step, a step-0 half of the next episode would be pruned
  // before its partner came.
  p.Add(State(0, 0, 10));
  Drain(p);
  p.Add(Det(0, 0, 10));
  EXPECT_EQ(Drain(p), (std::vector<Pair>{{0, 0, 10}}));
  EXPECT_EQ(p.dropped(), 0u);
}

}  // namespace
}  // namespace datri::runtime
