// Conformance suite of the bus, run against every backend compiled into this build.
// Every test is bounded in time (discovery and delivery waits of at most a few seconds).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "idl/bus.h"
#include "idl/topics.h"
#include "tests/conformance/samples.h"

namespace datri::bus::testing {
namespace {

constexpr uint32_t kDomain = 41;  // unique to this test binary
using std::chrono::milliseconds;

std::vector<std::string> BuiltBackends() {
  std::vector<std::string> out{"inproc"};
  if (BackendAvailable(Backend::kFastDds)) out.push_back("fastdds");
  if (BackendAvailable(Backend::kCycloneDds)) out.push_back("cyclonedds");
  return out;
}

class BusConformance : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Bus> NewBus() {
    BusOptions o;
    o.backend = ParseBackend(GetParam());
    o.domain_id = kDomain;
    return MakeBus(o);
  }
};

// Publisher and subscriber on two different buses (participants); `count` distinct samples.
template <class T>
void ExpectDelivered(Bus& pub_bus, Bus& sub_bus, const TopicInfo& topic, uint32_t count) {
  auto sub = sub_bus.Subscriber<T>(topic.name);
  auto pub = pub_bus.Publisher<T>(topic.name);
  ASSERT_TRUE(WaitUntil([&] { return pub.MatchedSubscribers() >= 1; })) << topic.name;
  std::vector<T> sent;
  for (uint32_t i = 0; i < count; ++i) sent.push_back(MakeSample<T>(i));
  const std::vector<T> got = PublishUntilReceived(pub, sub, sent);
  for (const T& m : sent) {
    EXPECT_NE(std::find(got.begin(), got.end(), m), got.end())
        << topic.name << ": a sample was not received field-for-field equal";
  }
  for (const T& r : got) {
    EXPECT_NE(std::find(sent.begin(), sent.end(), r), sent.end())
        << topic.name << ": received a sample that was never sent";
  }
}

TEST_P(BusConformance, EveryTopicDeliversEveryFieldUnchanged) {
  auto a = NewBus();
  auto b = NewBus();
  for (const TopicInfo& topic : TopicTable()) {
    SCOPED_TRACE(std::string(topic.name));
    // Two distinct samples, one where keep-last 1 would let the second replace the first.
    const uint32_t count = topic.qos.history_depth > 1 ? 2 : 1;
    VisitMessageType(topic.type, [&]<class T>(std::type_identity<T>) {
      ExpectDelivered<T>(*a, *b, topic, count);
    });
  }
}

TEST_P(BusConformance, SamePublisherAndSubscriberBusDelivers) {
  auto a = NewBus();
  auto sub = a->Subscriber<Episode>(kTopicEpisode);
  auto pub = a->Publisher<Episode>(kTopicEpisode);
  ASSERT_TRUE(WaitUntil([&] { return pub.MatchedSubscribers() >= 1; }));
  pub.Publish(MakeEpisode(3));
  ASSERT_TRUE(WaitUntil([&] { return sub.WaitFor(milliseconds(10)); }));
  const auto got = sub.Take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], MakeEpisode(3));
}

TEST_P(BusConformance, SeveralPublishersAndSubscribers) {
  auto bus_p1 = NewBus();
  auto bus_p2 = NewBus();
  auto bus_s1 = NewBus();
  auto bus_s2 = NewBus();
  auto s1 = bus_s1->Subscriber<Episode>(kTopicEpisode);
  auto s2 = bus_s2->Subscriber<Episode>(kTopicEpisode);
  auto p1 = bus_p1->Publisher<Episode>(kTopicEpisode);
  auto p2 = bus_p2->Publisher<Episode>(kTopicEpisode);
  ASSERT_TRUE(WaitUntil([&] {
    return p1.MatchedSubscribers() >= 2 && p2.MatchedSubscribers() >= 2 &&
           s1.MatchedPublishers() >= 2 && s2.MatchedPublishers() >= 2;
  }));
  // Reliable topic: each message published once must reach both subscribers exactly once.
  p1.Publish(MakeEpisode(1));
  p2.Publish(MakeEpisode(2));
  p1.Publish(MakeEpisode(3));
  for (auto* s : {&s1, &s2}) {
    std::vector<Episode> got;
    WaitUntil([&] {
      s->TakeInto(&got);
      return got.size() >= 3;
    });
    ASSERT_EQ(got.size(), 3u);
    EXPECT_EQ(std::count(got.begin(), got.end(), MakeEpisode(1)), 1);
    EXPECT_EQ(std::count(got.begin(), got.end(), MakeEpisode(2)), 1);
    EXPECT_EQ(std::count(got.begin(), got.end(), MakeEpisode(3)), 1);
    // Per-publisher order is kept.
    EXPECT_LT(std::find(got.begin(), got.end(), MakeEpisode(1)) - got.begin(),
              std::find(got.begin(), got.end(), MakeEpisode(3)) - got.begin());
  }
}

TEST_P(BusConformance, KeyedTopicDeliversSixteenAgents) {
  auto a = NewBus();
  auto b = NewBus();
  // Reliable keyed topic: 16 agents x 5 steps, each published once, must all arrive (the Fast DDS
  // default resource limit of 10 instances would silently lose 6 agents).
  auto sub = b->Subscriber<Transition>(kTopicTransition);
  auto pub = a->Publisher<Transition>(kTopicTransition);
  ASSERT_TRUE(WaitUntil([&] { return pub.MatchedSubscribers() >= 1; }));
  std::vector<Transition> sent;
  for (uint32_t step = 0; step < 5; ++step) {
    for (uint32_t agent = 0; agent < 16; ++agent) {
      Transition t = MakeTransition(agent);
      t.step = step;
      t.header.seq = step;
      sent.push_back(t);
      pub.Publish(t);
    }
  }
  std::vector<Transition> got;
  WaitUntil([&] {
    sub.TakeInto(&got);
    return got.size() >= sent.size();
  });
  ASSERT_EQ(got.size(), sent.size());
  for (const Transition& t : sent) {
    EXPECT_EQ(std::count(got.begin(), got.end(), t), 1) << "agent " << t.agent_id << " step "
                                                        << t.step;
  }
  // Best-effort keyed topic: every one of 16 agents' states gets through.
  auto ssub = b->Subscriber<AgentState>(kTopicAgentState);
  auto spub = a->Publisher<AgentState>(kTopicAgentState);
  ASSERT_TRUE(WaitUntil([&] { return spub.MatchedSubscribers() >= 1; }));
  std::vector<AgentState> states;
  for (uint32_t agent = 0; agent < 16; ++agent) states.push_back(MakeAgentState(agent));
  const auto got_states = PublishUntilReceived(spub, ssub, states);
  std::set<uint32_t> agents;
  for (const AgentState& s : got_states) agents.insert(s.agent_id);
  EXPECT_EQ(agents.size(), 16u);
}

TEST_P(BusConformance, LargePolicyWeightsDelivered) {
  auto a = NewBus();
  auto b = NewBus();
  auto sub = b->Subscriber<PolicyWeights>(kTopicPolicyWeights);
  auto pub = a->Publisher<PolicyWeights>(kTopicPolicyWeights);
  ASSERT_TRUE(WaitUntil([&] { return pub.MatchedSubscribers() >= 1; }));
  const PolicyWeights w = MakePolicyWeights(1, 64 * 1024);  // 256 kB of floats
  ASSERT_GE(w.tensors[0].data.size() * sizeof(float), 200u * 1024u);
  pub.Publish(w);
  std::vector<PolicyWeights> got;
  WaitUntil([&] {
    sub.TakeInto(&got);
    return !got.empty();
  });
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(got[0] == w);
}

TEST_P(BusConformance, TransientLocalLateJoinerGetsLastWeights) {
  auto a = NewBus();
  auto pub = a->Publisher<PolicyWeights>(kTopicPolicyWeights);
  pub.Publish(MakePolicyWeights(1, 60 * 1024));
  const PolicyWeights last = MakePolicyWeights(2, 60 * 1024);
  pub.Publish(last);
  auto b = NewBus();  // joins after both were published
  auto sub = b->Subscriber<PolicyWeights>(kTopicPolicyWeights);
  std::vector<PolicyWeights> got;
  WaitUntil([&] {
    sub.TakeInto(&got);
    return !got.empty();
  });
  // Give a wrongly kept older version the chance to arrive too.
  sub.WaitFor(milliseconds(200));
  sub.TakeInto(&got);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].version, last.version);
  EXPECT_TRUE(got[0] == last);
}

// Lockstep (reliable_all): a reader that matches only after the first samples were written
// still gets every one of them, as a step-locked run needs (discovery is asymmetric: a writer may
// count a reader as matched before the reader has matched the writer).
TEST_P(BusConformance, LockstepLateReaderGetsEverySample) {
  BusOptions o;
  o.backend = ParseBackend(GetParam());
  o.domain_id = kDomain;
  o.reliable_all = true;
  auto a = MakeBus(o);
  auto pub = a->Publisher<AgentState>(kTopicAgentState);
  constexpr uint32_t kCount = 20;  // below kLockstepDepth
  for (uint32_t i = 0; i < kCount; ++i) {
    AgentState m = MakeAgentState(i);
    m.agent_id = 0;
    m.step = i;
    pub.Publish(m);
  }
  auto b = MakeBus(o);
  auto sub = b->Subscriber<AgentState>(kTopicAgentState);
  std::vector<AgentState> got;
  WaitUntil([&] {
    sub.TakeInto(&got);
    return got.size() >= kCount;
  });
  std::set<uint32_t> steps;
  for (const AgentState& m : got) steps.insert(m.step);
  EXPECT_EQ(steps.size(), kCount);
  EXPECT_EQ(got.size(), kCount);
}

TEST_P(BusConformance, TeardownAndRecreate) {
  auto b = NewBus();
  auto sub = b->Subscriber<Episode>(kTopicEpisode);
  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE(round);
    auto a = NewBus();
    {
      auto pub = a->Publisher<Episode>(kTopicEpisode);
      ASSERT_TRUE(WaitUntil([&] { return pub.MatchedSubscribers() >= 1; }));
      ASSERT_TRUE(WaitUntil([&] { return sub.MatchedPublishers() == 1; }));
      pub.Publish(MakeEpisode(round));
      std::vector<Episode> got;
      WaitUntil([&] {
        sub.TakeInto(&got);
        return !got.empty();
      });
      ASSERT_EQ(got.size(), 1u);
      EXPECT_EQ(got[0], MakeEpisode(round));
    }
    // The publisher's destructor removed the writer: the subscriber sees it go.
    EXPECT_TRUE(WaitUntil([&] { return sub.MatchedPublishers() == 0; }));
    // A publisher may outlive its bus; destroying it afterwards is safe.
    auto pub2 = a->Publisher<Episode>(kTopicEpisode);
    a.reset();
  }
  EXPECT_TRUE(WaitUntil([&] { return sub.MatchedPublishers() == 0; }));
}

TEST_P(BusConformance, UnknownTopicIsAnError) {
  auto a = NewBus();
  try {
    a->Publisher<AgentState>("datri/no_such_topic");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown topic 'datri/no_such_topic'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("datri/agent_state"), std::string::npos) << e.what();
  }
  EXPECT_THROW(a->Subscriber<AgentState>("agent_state"), std::runtime_error);
}

TEST_P(BusConformance, WrongTypeForTopicIsAnError) {
  auto a = NewBus();
  try {
    a->Subscriber<Detection>(kTopicAgentState);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "datri bus: topic 'datri/agent_state' carries AgentState, not Detection");
  }
  EXPECT_THROW(a->Publisher<AgentState>(kTopicLinkAgentState), std::runtime_error);
}

TEST_P(BusConformance, WaitForTimesOutWithoutData) {
  auto a = NewBus();
  auto sub = a->Subscriber<TargetState>(kTopicTargetState);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(sub.WaitFor(milliseconds(100)));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, milliseconds(90));
  EXPECT_TRUE(sub.Take().empty());
}

// One waker on two subscribers of different topics: a sample on either wakes a waiter at once
// (long before its deadline), and without samples the waiter sleeps to its deadline.
TEST_P(BusConformance, OneWakerWakesOnEitherSubscriber) {
  auto a = NewBus();
  auto b = NewBus();
  auto states = b->Subscriber<AgentState>(kTopicAgentState);
  auto dets = b->Subscriber<Detection>(kTopicDetection);
  auto waker = std::make_shared<Waker>();
  states.WakeOnData(waker);
  dets.WakeOnData(waker);
  auto state_pub = a->Publisher<AgentState>(kTopicAgentState);
  auto det_pub = a->Publisher<Detection>(kTopicDetection);
  ASSERT_TRUE(WaitUntil([&] {
    return state_pub.MatchedSubscribers() >= 1 && det_pub.MatchedSubscribers() >= 1;
  }));

  std::uint64_t seen = waker->count();
  auto t0 = Waker::Clock::now();
  EXPECT_FALSE(waker->WaitUntil(seen, t0 + milliseconds(100)));
  EXPECT_GE(Waker::Clock::now() - t0, milliseconds(90));

  // Best-effort topics may lose a sample: publish again until one wakes the waiter.
  auto woken_by = [&](auto& pub, const auto& msg, auto& sub) {
    const auto deadline = Waker::Clock::now() + milliseconds(5000);
    while (Waker::Clock::now() < deadline) {
      seen = waker->count();
      pub.Publish(msg);
      const auto sent = Waker::Clock::now();
      if (waker->WaitUntil(seen, sent + milliseconds(1000))) {
        EXPECT_LT(Waker::Clock::now() - sent, milliseconds(900));
        return WaitUntil([&] { return !sub.Take().empty(); });
      }
    }
    return false;
  };
  EXPECT_TRUE(woken_by(det_pub, MakeSample<Detection>(1), dets));
  EXPECT_TRUE(woken_by(state_pub, MakeSample<AgentState>(2), states));
}

// Partitions: a reader in one receiver's link partition gets that partition's samples only, a
// reader with the pattern gets every partition's, a reader in the default partition none.
TEST_P(BusConformance, LinkPartitionsReachOnlyTheirReaders) {
  auto a = NewBus();
  auto b = NewBus();
  auto to3 = b->Subscriber<LinkAgentState>(kTopicLinkAgentState, LinkPartition(3));
  auto every = b->Subscriber<LinkAgentState>(kTopicLinkAgentState, kEveryLinkPartition);
  auto plain = b->Subscriber<LinkAgentState>(kTopicLinkAgentState);
  auto pub3 = a->Publisher<LinkAgentState>(kTopicLinkAgentState, LinkPartition(3));
  auto pub5 = a->Publisher<LinkAgentState>(kTopicLinkAgentState, LinkPartition(5));
  ASSERT_TRUE(WaitUntil([&] {
    return pub3.MatchedSubscribers() >= 2 && pub5.MatchedSubscribers() >= 1;
  }));
  EXPECT_EQ(pub3.MatchedSubscribers(), 2);  // to3 and every; not plain
  EXPECT_EQ(pub5.MatchedSubscribers(), 1);  // every
  LinkAgentState m3 = MakeSample<LinkAgentState>(1), m5 = MakeSample<LinkAgentState>(2);
  m3.dst_id = 3;
  m5.dst_id = 5;
  std::vector<LinkAgentState> got3, got_every, got_plain;
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(5000);
  auto has = [](const std::vector<LinkAgentState>& v, std::uint32_t dst) {
    return std::any_of(v.begin(), v.end(), [&](const auto& m) { return m.dst_id == dst; });
  };
  while (std::chrono::steady_clock::now() < deadline &&
         !(has(got3, 3) && has(got_every, 3) && has(got_every, 5))) {
    pub3.Publish(m3);
    pub5.Publish(m5);
    std::this_thread::sleep_for(milliseconds(50));
    to3.TakeInto(&got3);
    every.TakeInto(&got_every);
    plain.TakeInto(&got_plain);
  }
  EXPECT_TRUE(has(got3, 3));
  EXPECT_FALSE(has(got3, 5)) << "a sample of another receiver's partition arrived";
  EXPECT_TRUE(has(got_every, 3) && has(got_every, 5));
  EXPECT_TRUE(got_plain.empty()) << "the default partition received partitioned samples";
}

INSTANTIATE_TEST_SUITE_P(Backends, BusConformance, ::testing::ValuesIn(BuiltBackends()),
                         [](const auto& info) { return info.param; });

// ---- Backend-independent parts of the API ----

TEST(BusOptions, ParseBackendNames) {
  EXPECT_EQ(ParseBackend("fastdds"), Backend::kFastDds);
  EXPECT_EQ(ParseBackend("CycloneDDS"), Backend::kCycloneDds);
  EXPECT_EQ(ParseBackend("inproc"), Backend::kInproc);
  try {
    ParseBackend("zenoh");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown backend 'zenoh'"), std::string::npos);
  }
}

TEST(BusOptions, BackendNotBuiltIsAClearError) {
  for (Backend b : {Backend::kFastDds, Backend::kCycloneDds}) {
    if (BackendAvailable(b)) continue;
    BusOptions o;
    o.backend = b;
    try {
      MakeBus(o);
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("was not built"), std::string::npos) << e.what();
    }
  }
  BusOptions o;
  o.backend = Backend::kInproc;
  o.domain_id = 233;
  EXPECT_THROW(MakeBus(o), std::runtime_error);
}

TEST(BusOptions, EnvironmentOverrides) {
  setenv("DATRI_DDS", "cyclonedds", 1);
  setenv("DATRI_DDS_DOMAIN", "17", 1);
  setenv("DATRI_DDS_INTERFACE", "192.0.2.2", 1);
  setenv("DATRI_DDS_PEERS", "192.0.2.3,192.0.2.4", 1);
  const BusOptions o = BusOptionsFromEnv();
  EXPECT_EQ(o.backend, Backend::kCycloneDds);
  EXPECT_EQ(o.domain_id, 17u);
  EXPECT_EQ(o.interface, "192.0.2.2");
  EXPECT_EQ(o.peers, (std::vector<std::string>{"192.0.2.3", "192.0.2.4"}));
  setenv("DATRI_DDS_DOMAIN", "300", 1);
  EXPECT_THROW(BusOptionsFromEnv(), std::runtime_error);
  for (const char* v : {"DATRI_DDS", "DATRI_DDS_DOMAIN", "DATRI_DDS_INTERFACE", "DATRI_DDS_PEERS"}) {
    unsetenv(v);
  }
  EXPECT_EQ(BusOptionsFromEnv().interface, "127.0.0.1");
  EXPECT_EQ(EffectivePeers(BusOptionsFromEnv()), std::vector<std::string>{"127.0.0.1"});
}

TEST(TopicTable, ControlTopicsReliableStateTopicsBestEffort) {
  EXPECT_EQ(TopicTable().size(), 15u);
  for (const TopicInfo& t : TopicTable()) {
    const bool control = t.name == kTopicEpisode || t.name == kTopicTransition ||
                         t.name == kTopicPolicyWeights || t.name == kTopicChannelStats ||
                         t.name == kTopicStepDone || t.name == kTopicObserverReady;
    EXPECT_EQ(t.qos.reliability == Reliability::kReliable, control) << t.name;
    EXPECT_GE(t.qos.max_samples, t.qos.history_depth * t.qos.max_instances) << t.name;
    if (t.keyed) {
      EXPECT_GE(t.qos.max_instances, 16) << t.name;
    }
  }
  const TopicInfo& w = FindTopic(kTopicPolicyWeights);
  EXPECT_EQ(w.qos.durability, Durability::kTransientLocal);
  EXPECT_EQ(w.qos.history_depth, 1);
}

}  // namespace
}  // namespace datri::bus::testing
