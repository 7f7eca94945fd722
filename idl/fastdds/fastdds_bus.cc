// Fast DDS 2.9 backend.
//
// Configuration without XML profiles:
// - transport: one UDPv4 transport restricted to BusOptions::interface (builtin transports, i.e.
//   shared memory, off: the same path as other vendors and hosts); "" keeps the builtin ones.
// - discovery: builtin SPDP; unicast initial peers from EffectivePeers() (127.0.0.1 on loopback,
//   which has no multicast on Linux), ports of participant ids 0..kMaxPeersRange-1.
// - QoS from the topic table, with explicit resource limits (the Fast DDS default of 10 instances
//   would silently drop samples of keyed topics), heartbeat period 100 ms (default 3 s),
//   asynchronous publishing for large-data topics, data sharing off, history memory that may grow
//   (unbounded sequences).
//
// XML profiles, from BusOptions::profile_file and from the files Fast DDS reads by itself
// (FASTRTPS_DEFAULT_PROFILES_FILE, ./DEFAULT_FASTRTPS_PROFILES.xml), as ROS 2 users expect:
// - participant: the profile DATRI_DDS_PROFILE_NAME names, else the XML default participant
//   (is_default_profile); it replaces the transport and discovery settings above. Without
//   either, the settings above.
// - writers, readers: a data_writer or data_reader profile named after the topic (e.g.
//   "datri/episode"); without one, the settings above. The topic table still decides
//   reliability, durability, history and resource limits (lockstep, the transient-local policy
//   weights and keyed topics rely on them), asynchronous publishing of large data and data
//   sharing off; the profile decides the rest (heartbeat and ack timing, lifespan, deadline,
//   liveliness, latency budget, ...). Topic profiles are not read: Fast DDS 2.9 does not pass a
//   topic's QoS on to its writers and readers.
//
// DDS Security (BusOptions::security): the builtin plugins as participant properties, added to
// whichever participant QoS applies (a profile's security properties are replaced).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/attributes/ParticipantAttributes.h>
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "idl/backends.h"
#include "idl/fastdds/convert.h"

namespace datri::bus {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace xml = eprosima::fastrtps::xmlparser;
using eprosima::fastrtps::Duration_t;

constexpr uint32_t kMaxPeersRange = 32;  // participant ids probed per unicast peer

[[noreturn]] void Fail(const std::string& what) {
  throw std::runtime_error("datri bus (fastdds): " + what);
}

std::string EnvOr(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? v : fallback;
}

// Where the XML profiles came from, for error messages.
std::string ProfileSources(const BusOptions& options) {
  return "DATRI_DDS_PROFILE='" + options.profile_file + "', FASTRTPS_DEFAULT_PROFILES_FILE='" +
         EnvOr("FASTRTPS_DEFAULT_PROFILES_FILE", "") + "'";
}

// The participant QoS of an XML profile if one applies (see the top of the file).
bool XmlParticipantQos(const BusOptions& options, dds::DomainParticipantQos* qos) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  const std::string name = EnvOr("DATRI_DDS_PROFILE_NAME", "");
  if (!name.empty()) {
    if (factory->get_participant_qos_from_profile(name, *qos) != ReturnCode_t::RETCODE_OK) {
      Fail("DATRI_DDS_PROFILE_NAME: no participant profile '" + name +
           "' in the XML profiles loaded (" + ProfileSources(options) + ")");
    }
    return true;
  }
  eprosima::fastrtps::ParticipantAttributes xml_default;
  xml::XMLProfileManager::getDefaultParticipantAttributes(xml_default);
  if (options.profile_file.empty() && xml_default == eprosima::fastrtps::ParticipantAttributes()) {
    return false;  // no file, or one without an is_default_profile participant
  }
  // The factory keeps the default it computed before the last file was loaded until it is reset.
  factory->set_default_participant_qos(dds::PARTICIPANT_QOS_DEFAULT);
  factory->get_default_participant_qos(*qos);
  return true;
}

// The bus's own participant settings (see the top of the file).
dds::DomainParticipantQos OwnParticipantQos(const BusOptions& options) {
  dds::DomainParticipantQos pqos = dds::PARTICIPANT_QOS_DEFAULT;
  pqos.name("datri");
  auto& discovery = pqos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = Duration_t(10, 0);
  discovery.leaseDuration_announcementperiod = Duration_t(1, 0);
  if (!options.interface.empty()) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back(options.interface);
    udp->maxInitialPeersRange = kMaxPeersRange;
    udp->sendBufferSize = 1 << 21;
    udp->receiveBufferSize = 1 << 21;
    pqos.transport().use_builtin_transports = false;
    pqos.transport().user_transports.push_back(udp);
  }
  for (const std::string& peer : EffectivePeers(options)) {
    rtps::Locator_t locator;
    if (!rtps::IPLocator::setIPv4(locator, peer)) Fail("bad peer address '" + peer + "'");
    locator.kind = LOCATOR_KIND_UDPv4;
    locator.port = 0;  // 0: the well-known ports of participant ids 0..range-1
    pqos.wire_protocol().builtin.initialPeersList.push_back(locator);
  }
  return pqos;
}

// Fast DDS 2.9 reads "file://" + path only (not the "file:" + path of the DDS Security spec).
std::string FileUri(const std::string& path) { return "file://" + path; }

// The builtin plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC) with the files of `security`.
void SetSecurityProperties(const SecurityOptions& security, dds::DomainParticipantQos* qos) {
  const SecurityFiles f = ResolveSecurityFiles(security);
  auto& props = qos->properties().properties();
  // A profile may bring its own dds.sec.* properties; two values of one property are ambiguous.
  std::erase_if(props, [](const rtps::Property& p) { return p.name().starts_with("dds.sec."); });
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back(auth + "identity_ca", FileUri(f.identity_ca));
  props.emplace_back(auth + "identity_certificate", FileUri(f.certificate));
  props.emplace_back(auth + "private_key", FileUri(f.private_key));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back(access + "permissions_ca", FileUri(f.permissions_ca));
  props.emplace_back(access + "governance", FileUri(f.governance));
  props.emplace_back(access + "permissions", FileUri(f.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

dds::DomainParticipantQos ParticipantQos(const BusOptions& options) {
  dds::DomainParticipantQos qos;
  if (!XmlParticipantQos(options, &qos)) qos = OwnParticipantQos(options);
  if (options.security.enabled) SetSecurityProperties(options.security, &qos);
  return qos;
}

// Owns the participant, its publisher/subscriber and topics; shared by the bus and every entity.
class Context {
 public:
  explicit Context(const BusOptions& options) {
    if (options.security.enabled) {
      access_hint_ = " (DDS Security: do the permissions of '" + options.security.identity +
                     "' allow it?)";
    }
    auto* factory = dds::DomainParticipantFactory::get_instance();
    // Reads FASTRTPS_DEFAULT_PROFILES_FILE (once per process) before any default is queried.
    factory->load_profiles();
    if (!options.profile_file.empty() &&
        factory->load_XML_profiles_file(options.profile_file) != ReturnCode_t::RETCODE_OK) {
      Fail("cannot load XML profiles file '" + options.profile_file + "'");
    }
    const dds::DomainParticipantQos pqos = ParticipantQos(options);
    participant_ = factory->create_participant(options.domain_id, pqos);
    if (participant_ == nullptr) {
      Fail("cannot create a participant on domain " + std::to_string(options.domain_id) +
           " (interface '" + options.interface + "')" +
           (options.security.enabled
                ? "; DDS Security is on: are the certificate, key, governance and permissions "
                  "of '" + options.security.identity + "' in '" + options.security.dir +
                  "' valid and signed by its ca.pem? (Fast DDS logs why above)"
                : std::string()));
    }
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      Close();
      Fail("cannot create publisher/subscriber");
    }
  }
  ~Context() { Close(); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  template <class T>
  dds::Topic* GetTopic(const TopicInfo& info) {
    std::lock_guard lock(mutex_);
    const std::string name(info.name);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    dds::TypeSupport type(new typename fastdds::VendorType<T>::PubSubType());
    if (participant_->find_type(type.get_type_name()) == nullptr &&
        type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      Fail("cannot register type " + type.get_type_name());
    }
    dds::Topic* topic =
        participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (topic == nullptr) Fail("cannot create topic '" + name + "'" + access_hint_);
    topics_[name] = topic;
    return topic;
  }

  dds::Publisher* publisher() const { return publisher_; }
  dds::Subscriber* subscriber() const { return subscriber_; }
  // A publisher / subscriber of its own in `partition` (the caller deletes it with
  // DeletePublisher / DeleteSubscriber); partitions are a publisher's and subscriber's QoS.
  dds::Publisher* NewPublisher(std::string_view partition) {
    dds::PublisherQos qos = dds::PUBLISHER_QOS_DEFAULT;
    qos.partition().push_back(std::string(partition).c_str());
    dds::Publisher* p = participant_->create_publisher(qos);
    if (p == nullptr) Fail("cannot create a publisher in partition '" + std::string(partition) + "'");
    return p;
  }
  dds::Subscriber* NewSubscriber(std::string_view partition) {
    dds::SubscriberQos qos = dds::SUBSCRIBER_QOS_DEFAULT;
    qos.partition().push_back(std::string(partition).c_str());
    dds::Subscriber* s = participant_->create_subscriber(qos);
    if (s == nullptr) Fail("cannot create a subscriber in partition '" + std::string(partition) + "'");
    return s;
  }
  void DeletePublisher(dds::Publisher* p) { participant_->delete_publisher(p); }
  void DeleteSubscriber(dds::Subscriber* s) { participant_->delete_subscriber(s); }
  // Appended to the error of a refused writer or reader: access control refuses them.
  const std::string& access_hint() const { return access_hint_; }

 private:
  void Close() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }

  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, dds::Topic*> topics_;
  std::string access_hint_;
};

// The QoS of the writer on `topic`: its data_writer profile if the XML has one, else ours.
dds::DataWriterQos WriterBaseQos(dds::Publisher* publisher, const std::string& topic) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  eprosima::fastrtps::PublisherAttributes unused;
  if (xml::XMLProfileManager::fillPublisherAttributes(topic, unused, false) ==
          xml::XMLP_ret::XML_OK &&
      publisher->get_datawriter_qos_from_profile(topic, qos) == ReturnCode_t::RETCODE_OK) {
    return qos;
  }
  qos.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, 100'000'000);
  return qos;
}

dds::DataReaderQos ReaderBaseQos(dds::Subscriber* subscriber, const std::string& topic) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  eprosima::fastrtps::SubscriberAttributes unused;
  if (xml::XMLProfileManager::fillSubscriberAttributes(topic, unused, false) ==
          xml::XMLP_ret::XML_OK &&
      subscriber->get_datareader_qos_from_profile(topic, qos) == ReturnCode_t::RETCODE_OK) {
    return qos;
  }
  return dds::DATAREADER_QOS_DEFAULT;
}

template <class Qos>
void ApplyCommonQos(const TopicQos& q, Qos* qos) {
  qos->reliability().kind = q.reliability == Reliability::kReliable
                                ? dds::RELIABLE_RELIABILITY_QOS
                                : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos->reliability().max_blocking_time = Duration_t(1, 0);
  qos->durability().kind = q.durability == Durability::kTransientLocal
                               ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                               : dds::VOLATILE_DURABILITY_QOS;
  qos->history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos->history().depth = q.history_depth;
  qos->resource_limits().max_samples = q.max_samples;
  qos->resource_limits().max_instances = q.max_instances;
  qos->resource_limits().max_samples_per_instance = q.history_depth;
  qos->resource_limits().allocated_samples = std::min(q.max_samples, 32);
  qos->endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  qos->data_sharing().off();
}

template <class T>
class FastPublisher final : public PublisherImpl {
 public:
  FastPublisher(std::shared_ptr<Context> ctx, const TopicInfo& info) : ctx_(std::move(ctx)) {
    dds::Topic* topic = ctx_->GetTopic<T>(info);
    if (!info.partition.empty()) own_ = ctx_->NewPublisher(info.partition);
    dds::Publisher* publisher = own_ ? own_ : ctx_->publisher();
    dds::DataWriterQos qos = WriterBaseQos(publisher, std::string(info.name));
    ApplyCommonQos(info.qos, &qos);
    if (info.qos.large_data) qos.publish_mode().kind = dds::ASYNCHRONOUS_PUBLISH_MODE;
    writer_ = publisher->create_datawriter(topic, qos);
    if (writer_ == nullptr) {
      if (own_) ctx_->DeletePublisher(own_);
      Fail("cannot create a writer on '" + std::string(info.name) + "'" + ctx_->access_hint());
    }
    name_ = info.name;
  }
  ~FastPublisher() override {
    dds::Publisher* publisher = own_ ? own_ : ctx_->publisher();
    publisher->delete_datawriter(writer_);
    if (own_) ctx_->DeletePublisher(own_);
  }

  void Publish(const void* msg) override {
    fastdds::ToVendor(*static_cast<const T*>(msg), &sample_);
    if (!writer_->write(&sample_)) Fail("write on '" + name_ + "' failed");
  }
  int MatchedSubscribers() const override {
    dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

 private:
  std::shared_ptr<Context> ctx_;
  dds::Publisher* own_ = nullptr;  // in the endpoint's partition, if it has one
  dds::DataWriter* writer_ = nullptr;
  std::string name_;
  typename fastdds::VendorType<T>::type sample_;
};

template <class T>
class FastSubscriber final : public SubscriberImpl {
 public:
  FastSubscriber(std::shared_ptr<Context> ctx, const TopicInfo& info) : ctx_(std::move(ctx)) {
    dds::Topic* topic = ctx_->GetTopic<T>(info);
    if (!info.partition.empty()) own_ = ctx_->NewSubscriber(info.partition);
    dds::Subscriber* subscriber = own_ ? own_ : ctx_->subscriber();
    dds::DataReaderQos qos = ReaderBaseQos(subscriber, std::string(info.name));
    ApplyCommonQos(info.qos, &qos);
    reader_ = subscriber->create_datareader(topic, qos);
    if (reader_ == nullptr) {
      if (own_) ctx_->DeleteSubscriber(own_);
      Fail("cannot create a reader on '" + std::string(info.name) + "'" + ctx_->access_hint());
    }
  }
  ~FastSubscriber() override {
    if (waker_) reader_->set_listener(nullptr);
    dds::Subscriber* subscriber = own_ ? own_ : ctx_->subscriber();
    subscriber->delete_datareader(reader_);
    if (own_) ctx_->DeleteSubscriber(own_);
  }

  void Take(void* out) override {
    auto* v = static_cast<std::vector<T>*>(out);
    dds::SampleInfo info;
    while (reader_->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      T msg;
      fastdds::FromVendor(sample_, &msg);
      v->push_back(std::move(msg));
    }
  }
  bool WaitFor(std::chrono::nanoseconds timeout) override {
    if (reader_->get_unread_count() > 0) return true;
    const int64_t ns = std::max<int64_t>(0, timeout.count());
    return reader_->wait_for_unread_message(
        Duration_t(static_cast<int32_t>(ns / 1'000'000'000),
                   static_cast<uint32_t>(ns % 1'000'000'000)));
  }
  void WakeOnData(std::shared_ptr<Waker> waker) override {
    waker_ = std::move(waker);
    listener_.waker = waker_.get();
    if (reader_->set_listener(&listener_, dds::StatusMask::data_available()) !=
        ReturnCode_t::RETCODE_OK)
      Fail("cannot set a listener on a reader");
  }
  int MatchedPublishers() const override {
    dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

 private:
  struct Listener final : dds::DataReaderListener {
    void on_data_available(dds::DataReader*) override { waker->Notify(); }
    Waker* waker = nullptr;
  };

  std::shared_ptr<Context> ctx_;
  dds::Subscriber* own_ = nullptr;  // in the endpoint's partition, if it has one
  dds::DataReader* reader_ = nullptr;
  typename fastdds::VendorType<T>::type sample_;
  std::shared_ptr<Waker> waker_;
  Listener listener_;
};

class FastDdsBus final : public Bus {
 public:
  explicit FastDdsBus(const BusOptions& options) : ctx_(std::make_shared<Context>(options)) {}
  Backend backend() const override { return Backend::kFastDds; }

 protected:
  std::unique_ptr<PublisherImpl> CreatePublisher(const TopicInfo& topic) override {
    return VisitMessageType(topic.type, [&]<class T>(std::type_identity<T>)
                                            -> std::unique_ptr<PublisherImpl> {
      return std::make_unique<FastPublisher<T>>(ctx_, topic);
    });
  }
  std::unique_ptr<SubscriberImpl> CreateSubscriber(const TopicInfo& topic) override {
    return VisitMessageType(topic.type, [&]<class T>(std::type_identity<T>)
                                            -> std::unique_ptr<SubscriberImpl> {
      return std::make_unique<FastSubscriber<T>>(ctx_, topic);
    });
  }

 private:
  std::shared_ptr<Context> ctx_;
};

}  // namespace

std::unique_ptr<Bus> MakeFastDdsBus(const BusOptions& options) {
  return std::make_unique<FastDdsBus>(options);
}

}  // namespace datri::bus
