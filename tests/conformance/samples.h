// Deterministic message samples with non-trivial values in every field (distinct per field and
// per index), shared by the conformance tests and the peer process.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "idl/bus.h"
#include "idl/messages.h"

namespace datri::bus::testing {

Header MakeHeader(uint32_t i);
AgentState MakeAgentState(uint32_t i);
TargetState MakeTargetState(uint32_t i);
Detection MakeDetection(uint32_t i);
TargetEstimate MakeTargetEstimate(uint32_t i);
TargetTrack MakeTargetTrack(uint32_t i);
Episode MakeEpisode(uint32_t i);
Transition MakeTransition(uint32_t i);
// `floats` values in total over a few tensors (4 bytes each on the wire).
PolicyWeights MakePolicyWeights(uint32_t i, std::size_t floats = 1000);
ChannelStats MakeChannelStats(uint32_t i);
StepDone MakeStepDone(uint32_t i);
ObserverReady MakeObserverReady(uint32_t i);
LinkAgentState MakeLinkAgentState(uint32_t i);
LinkDetection MakeLinkDetection(uint32_t i);

template <class T> T MakeSample(uint32_t i);
template <> inline AgentState MakeSample(uint32_t i) { return MakeAgentState(i); }
template <> inline TargetState MakeSample(uint32_t i) { return MakeTargetState(i); }
template <> inline Detection MakeSample(uint32_t i) { return MakeDetection(i); }
template <> inline TargetEstimate MakeSample(uint32_t i) { return MakeTargetEstimate(i); }
template <> inline TargetTrack MakeSample(uint32_t i) { return MakeTargetTrack(i); }
template <> inline Episode MakeSample(uint32_t i) { return MakeEpisode(i); }
template <> inline Transition MakeSample(uint32_t i) { return MakeTransition(i); }
template <> inline PolicyWeights MakeSample(uint32_t i) { return MakePolicyWeights(i); }
template <> inline ChannelStats MakeSample(uint32_t i) { return MakeChannelStats(i); }
template <> inline StepDone MakeSample(uint32_t i) { return MakeStepDone(i); }
template <> inline ObserverReady MakeSample(uint32_t i) { return MakeObserverReady(i); }
template <> inline LinkAgentState MakeSample(uint32_t i) { return MakeLinkAgentState(i); }
template <> inline LinkDetection MakeSample(uint32_t i) { return MakeLinkDetection(i); }

// Waits until pred() holds or `timeout` passed; returns pred().
template <class Pred>
bool WaitUntil(Pred pred, std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// Publishes `msgs` repeatedly (every ~50 ms; best-effort topics may lose the first ones) until
// `sub` has received each of them at least once or `timeout` passed. Returns the messages
// received (all, including repeats).
template <class T>
std::vector<T> PublishUntilReceived(TopicPublisher<T>& pub, TopicSubscriber<T>& sub,
                                    const std::vector<T>& msgs,
                                    std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
  std::vector<T> received;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto all_seen = [&] {
    for (const T& m : msgs) {
      bool found = false;
      for (const T& r : received) found = found || (r == m);
      if (!found) return false;
    }
    return true;
  };
  while (std::chrono::steady_clock::now() < deadline) {
    for (const T& m : msgs) pub.Publish(m);
    sub.WaitFor(std::chrono::milliseconds(50));
    sub.TakeInto(&received);
    if (all_seen()) break;
  }
  return received;
}

}  // namespace datri::bus::testing
