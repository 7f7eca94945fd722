// Fast DDS honours the XML profiles file named by FASTRTPS_DEFAULT_PROFILES_FILE (set by ctest to
// fastdds_profiles_test.xml): the bus's participant takes the XML default participant profile, or
// the one DATRI_DDS_PROFILE_NAME names, and its writers and readers take the profiles named after
// their topic, while the topic table keeps its reliability and durability.
//
// The reference is what another participant discovers on the wire (a plain Fast DDS participant
// with a listener): participant names and endpoint QoS as announced, independent of the bus code.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "idl/bus.h"
#include "idl/topics.h"
#include "tests/conformance/samples.h"

namespace datri::bus::testing {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::Duration_t;

// Unique to this test binary, one per test so they may run in parallel.
constexpr uint32_t kDomainDefault = 43;
constexpr uint32_t kDomainNamed = 44;
constexpr uint32_t kDomainEndpoints = 45;
constexpr auto kTimeout = std::chrono::seconds(10);

// A participant outside the bus that records what it discovers.
class Observer : public dds::DomainParticipantListener {
 public:
  explicit Observer(uint32_t domain) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    factory->load_profiles();  // a profile query alone does not read the file
    dds::DomainParticipantQos qos;
    // The XML's loopback transport, under a name no bus participant has.
    if (factory->get_participant_qos_from_profile("datri_test_named", qos) !=
        ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("FASTRTPS_DEFAULT_PROFILES_FILE was not loaded");
    }
    qos.name("observer");
    participant_ = factory->create_participant(domain, qos, this);
    if (participant_ == nullptr) throw std::runtime_error("cannot create the observer");
  }
  ~Observer() override {
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  void on_participant_discovery(dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    std::lock_guard lock(mutex_);
    participants_.insert(info.info.m_participantName.to_string());
    changed_.notify_all();
  }
  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    std::lock_guard lock(mutex_);
    writers_[info.info.topicName().to_string()] = info.info.m_qos;
    changed_.notify_all();
  }
  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    std::lock_guard lock(mutex_);
    readers_[info.info.topicName().to_string()] = info.info.m_qos;
    changed_.notify_all();
  }

  bool WaitParticipant(const std::string& name) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, kTimeout, [&] { return participants_.count(name) > 0; });
  }
  std::set<std::string> Participants() {
    std::lock_guard lock(mutex_);
    return participants_;
  }
  // The announced QoS of the first writer / reader seen on `topic`; throws after the timeout.
  eprosima::fastrtps::WriterQos Writer(std::string_view topic) {
    return Wait(writers_, std::string(topic));
  }
  eprosima::fastrtps::ReaderQos Reader(std::string_view topic) {
    return Wait(readers_, std::string(topic));
  }

 private:
  template <class Map>
  typename Map::mapped_type Wait(Map& map, const std::string& topic) {
    std::unique_lock lock(mutex_);
    if (!changed_.wait_for(lock, kTimeout, [&] { return map.count(topic) > 0; })) {
      throw std::runtime_error("no endpoint on '" + topic + "' discovered");
    }
    return map.at(topic);
  }

  dds::DomainParticipant* participant_ = nullptr;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::set<std::string> participants_;
  std::map<std::string, eprosima::fastrtps::WriterQos> writers_;
  std::map<std::string, eprosima::fastrtps::ReaderQos> readers_;
};

std::unique_ptr<Bus> FastDdsBus(uint32_t domain) {
  BusOptions o;
  o.backend = Backend::kFastDds;
  o.domain_id = domain;
  return MakeBus(o);
}

// DATRI_DDS_PROFILE_NAME for the lifetime of the object.
class ProfileName {
 public:
  explicit ProfileName(const char* name) { setenv("DATRI_DDS_PROFILE_NAME", name, 1); }
  ~ProfileName() { unsetenv("DATRI_DDS_PROFILE_NAME"); }
};

TEST(FastDdsProfiles, TheXmlDefaultParticipantProfileIsUsed) {
  Observer observer(kDomainDefault);
  auto bus = FastDdsBus(kDomainDefault);
  EXPECT_TRUE(observer.WaitParticipant("datri_xml_default"));
  // Without the file the bus names its participant "datri".
  EXPECT_EQ(observer.Participants().count("datri"), 0u);
}

TEST(FastDdsProfiles, DatriDdsProfileNamePicksANamedParticipantProfile) {
  Observer observer(kDomainNamed);
  std::unique_ptr<Bus> bus;
  {
    ProfileName name("datri_test_named");
    bus = FastDdsBus(kDomainNamed);
  }
  EXPECT_TRUE(observer.WaitParticipant("datri_xml_named"));
  EXPECT_EQ(observer.Participants().count("datri_xml_default"), 0u);
}

TEST(FastDdsProfiles, AnUnknownProfileNameIsRejectedByName) {
  ProfileName name("no_such_profile");
  try {
    FastDdsBus(kDomainNamed);
    FAIL() << "a missing participant profile was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("DATRI_DDS_PROFILE_NAME"), std::string::npos) << what;
    EXPECT_NE(what.find("no_such_profile"), std::string::npos) << what;
  }
}

TEST(FastDdsProfiles, TopicProfilesSetEndpointQosAndTheTopicTableKeepsItsGuarantees) {
  Observer observer(kDomainEndpoints);
  auto bus = FastDdsBus(kDomainEndpoints);
  auto episode_pub = bus->Publisher<Episode>(kTopicEpisode);
  auto episode_sub = bus->Subscriber<Episode>(kTopicEpisode);
  auto truth_pub = bus->Publisher<TargetState>(kTopicTargetState);

  const TopicInfo& episode = FindTopic(kTopicEpisode);
  ASSERT_EQ(episode.qos.reliability, Reliability::kReliable);
  ASSERT_EQ(episode.qos.durability, Durability::kTransientLocal);

  const eprosima::fastrtps::WriterQos writer = observer.Writer(kTopicEpisode);
  EXPECT_EQ(writer.m_lifespan.duration, Duration_t(7, 0)) << "the data_writer profile's lifespan";
  EXPECT_EQ(writer.m_reliability.kind, dds::RELIABLE_RELIABILITY_QOS) << "the table's reliability";
  EXPECT_EQ(writer.m_durability.kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS)
      << "the table's durability";

  const eprosima::fastrtps::ReaderQos reader = observer.Reader(kTopicEpisode);
  EXPECT_EQ(reader.m_latencyBudget.duration, Duration_t(0, 250'000'000))
      << "the data_reader profile's latency budget";
  EXPECT_EQ(reader.m_reliability.kind, dds::RELIABLE_RELIABILITY_QOS) << "the table's reliability";

  // A topic without a profile keeps the defaults (infinite lifespan) and the table's QoS.
  const eprosima::fastrtps::WriterQos truth = observer.Writer(kTopicTargetState);
  EXPECT_EQ(truth.m_lifespan.duration, dds::LifespanQosPolicy().duration);
  EXPECT_EQ(truth.m_reliability.kind, dds::BEST_EFFORT_RELIABILITY_QOS);

  // The endpoints the profiles configured still deliver.
  const Episode sent = MakeSample<Episode>(3);
  const std::vector<Episode> got = PublishUntilReceived(episode_pub, episode_sub, {sent});
  EXPECT_NE(std::find(got.begin(), got.end(), sent), got.end());
}

}  // namespace
}  // namespace datri::bus::testing
