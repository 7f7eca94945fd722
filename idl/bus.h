// Vendor-neutral publish/subscribe bus.
//
//   datri::bus::BusOptions options = datri::bus::BusOptionsFromEnv();   // DATRI_DDS=cyclonedds ...
//   std::unique_ptr<datri::bus::Bus> bus = datri::bus::MakeBus(options);
//   auto pub = bus->Publisher<datri::bus::AgentState>(datri::bus::kTopicAgentState);
//   auto sub = bus->Subscriber<datri::bus::AgentState>(datri::bus::kTopicAgentState);
//   pub.Publish(state);
//   if (sub.WaitFor(std::chrono::milliseconds(100))) for (auto& s : sub.Take()) { ... }
//
// Topic names, types and QoS come from idl/topics.h. Publishers and subscribers are RAII handles
// (movable, not copyable); their destructor deletes the vendor entities. They keep the bus's
// participant alive, so they may outlive the Bus object. Errors (unknown topic, wrong type for a
// topic, backend not built, vendor failure) throw std::runtime_error with a message that says what
// and where. A publisher/subscriber object is not to be used from several threads at once;
// different objects may be used from different threads.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "idl/messages.h"
#include "idl/topics.h"

namespace datri::bus {

enum class Backend { kFastDds, kCycloneDds, kInproc };

// "fastdds" | "cyclonedds" | "inproc" (case-insensitive; also "fast", "cyclone"); throws otherwise.
Backend ParseBackend(std::string_view name);
std::string_view BackendName(Backend backend);
// Whether the backend was compiled into this build.
bool BackendAvailable(Backend backend);

// DDS Security with the builtin plugins: PKI-DH authentication, Access-Permissions access
// control, AES-GCM-GMAC cryptography. Every participant of a secured domain needs it: an
// unsecured one (or one with a certificate of another CA) discovers nothing of it.
struct SecurityOptions {
  bool enabled = false;
  // The folder deploy/security/make-certs.sh wrote: ca.pem, governance.p7s and one folder per
  // identity with cert.pem, key.pem and permissions.p7s.
  std::string dir;
  // Whose certificate, key and permissions the participant uses: a folder of `dir` (target,
  // channel, estimator, agent_<i>, trainer, launcher, channel-load).
  std::string identity;

  bool operator==(const SecurityOptions&) const = default;
};

// The files a secured participant is configured with (absolute paths).
struct SecurityFiles {
  std::string identity_ca;
  std::string certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;
};

// The files of `security` in make-certs.sh's layout; throws std::runtime_error naming the first
// one that is missing (or an empty dir or identity).
SecurityFiles ResolveSecurityFiles(const SecurityOptions& security);

struct BusOptions {
  Backend backend = Backend::kFastDds;
  // DDS domain id, 0..232 (Fast DDS/Cyclone port mapping limit). inproc: separates buses too.
  uint32_t domain_id = 0;
  // IPv4 address of the network interface DDS uses. Default loopback: everything on one host
  // works without configuration and nothing leaks onto the LAN. "" = all interfaces with the
  // vendor's default discovery (multicast). For a LAN give the host's address on that LAN.
  std::string interface = "127.0.0.1";
  // Unicast discovery peers (IPv4 addresses). Empty: 127.0.0.1 when `interface` is a loopback
  // address (loopback has no multicast on Linux), else multicast discovery only.
  std::vector<std::string> peers;
  // Vendor configuration file that replaces all of the above transport settings:
  // Fast DDS: an XML profiles file whose participant profile has is_default_profile="true";
  // Cyclone DDS: a Cyclone XML configuration file. Empty = built-in configuration, except that
  // for Cyclone a set CYCLONEDDS_URI environment variable is honoured.
  std::string profile_file;
  // Lockstep mode: every topic reliable and transient-local with a keep-last depth of at least
  // kLockstepDepth, so a step-locked run never loses a sample (it waits for all of them instead),
  // not even one written before its reader had matched the writer.
  bool reliable_all = false;
  // DDS Security of the participant (not for inproc: MakeBus refuses it).
  SecurityOptions security;
};

inline constexpr int32_t kLockstepDepth = 64;

// `topic` reliable, transient-local and at least kLockstepDepth deep when `reliable_all`.
TopicInfo EffectiveTopic(const TopicInfo& topic, bool reliable_all);

// `base` overridden by the environment: DATRI_DDS (backend name), DATRI_DDS_DOMAIN,
// DATRI_DDS_INTERFACE, DATRI_DDS_PEERS (comma-separated), DATRI_DDS_PROFILE,
// DATRI_DDS_SECURITY (on|off, also 1|0, true|false), DATRI_DDS_SECURITY_DIR. The identity is the
// caller's to set (each process has its own). Throws on bad values.
BusOptions BusOptionsFromEnv(BusOptions base = {});

// One wake-up for the samples of several subscribers: a process that waits both for input and
// for a time of its own (the channel's next release) sleeps on one of these instead of polling.
//   auto waker = std::make_shared<bus::Waker>();
//   sub_a.WakeOnData(waker);  sub_b.WakeOnData(waker);
//   std::uint64_t seen = waker->count();
//   ... take what is there ...
//   waker->WaitUntil(seen, next_release);  // returns at the deadline or on any new sample
// Notify is called by the backends from their receive threads.
class Waker {
 public:
  using Clock = std::chrono::steady_clock;
  void Notify() {
    {
      std::lock_guard lock(mutex_);
      ++count_;
    }
    cv_.notify_all();
  }
  // Notifications so far; pass it to WaitUntil to miss none that came in between.
  std::uint64_t count() const {
    std::lock_guard lock(mutex_);
    return count_;
  }
  // Blocks until a notification after `seen` or the deadline; true when notified.
  bool WaitUntil(std::uint64_t seen, Clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    return cv_.wait_until(lock, deadline, [&] { return count_ != seen; });
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t count_ = 0;
};

// ---- Backend interface (implemented by idl/fastdds, idl/cyclonedds, idl/inproc) ----

class PublisherImpl {
 public:
  virtual ~PublisherImpl() = default;
  // `msg` points to the application struct of the topic's type.
  virtual void Publish(const void* msg) = 0;
  virtual int MatchedSubscribers() const = 0;
};

class SubscriberImpl {
 public:
  virtual ~SubscriberImpl() = default;
  // `out` points to a std::vector<T> of the topic's type; new samples are appended.
  virtual void Take(void* out) = 0;
  virtual bool WaitFor(std::chrono::nanoseconds timeout) = 0;
  // From now on every sample received calls waker->Notify() (at most one waker per subscriber).
  virtual void WakeOnData(std::shared_ptr<Waker> waker) = 0;
  virtual int MatchedPublishers() const = 0;
};

template <class T>
class TopicPublisher {
 public:
  explicit TopicPublisher(std::unique_ptr<PublisherImpl> impl) : impl_(std::move(impl)) {}
  // Sends one message (copied); throws std::runtime_error if the vendor refuses it.
  void Publish(const T& msg) { impl_->Publish(&msg); }
  // Subscribers currently matched (discovered) on this topic; for discovery waits and tests.
  int MatchedSubscribers() const { return impl_->MatchedSubscribers(); }

 private:
  std::unique_ptr<PublisherImpl> impl_;
};

template <class T>
class TopicSubscriber {
 public:
  explicit TopicSubscriber(std::unique_ptr<SubscriberImpl> impl) : impl_(std::move(impl)) {}
  // All samples received since the last call, oldest first (per publisher and key).
  std::vector<T> Take() {
    std::vector<T> out;
    impl_->Take(&out);
    return out;
  }
  // Appends to `out` (lets the caller reuse a vector).
  void TakeInto(std::vector<T>* out) { impl_->Take(out); }
  // Blocks until at least one sample is available or `timeout` passed; true if data is available.
  bool WaitFor(std::chrono::nanoseconds timeout) { return impl_->WaitFor(timeout); }
  // Each sample received from now on notifies `waker` (see Waker), once per subscriber.
  void WakeOnData(std::shared_ptr<Waker> waker) { impl_->WakeOnData(std::move(waker)); }
  int MatchedPublishers() const { return impl_->MatchedPublishers(); }

 private:
  std::unique_ptr<SubscriberImpl> impl_;
};

class Bus {
 public:
  virtual ~Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  // `partition`: the DDS partition of the endpoint (TopicInfo::partition; empty: the default).
  template <class T>
  TopicPublisher<T> Publisher(std::string_view topic, std::string_view partition = {}) {
    TopicInfo info = EffectiveTopic(FindTopic(topic), reliable_all_);
    CheckTopicType(info, MessageTraits<T>::kType);
    info.partition = partition;
    return TopicPublisher<T>(CreatePublisher(info));
  }

  template <class T>
  TopicSubscriber<T> Subscriber(std::string_view topic, std::string_view partition = {}) {
    TopicInfo info = EffectiveTopic(FindTopic(topic), reliable_all_);
    CheckTopicType(info, MessageTraits<T>::kType);
    info.partition = partition;
    return TopicSubscriber<T>(CreateSubscriber(info));
  }

  virtual Backend backend() const = 0;
  // Applies to publishers and subscribers created afterwards (MakeBus sets it from the options).
  void SetReliableAll(bool on) { reliable_all_ = on; }

 protected:
  Bus() = default;
  // `topic` is an entry of TopicTable(), QoS per EffectiveTopic (a temporary: the backend copies
  // what it keeps); the type has been checked.
  virtual std::unique_ptr<PublisherImpl> CreatePublisher(const TopicInfo& topic) = 0;
  virtual std::unique_ptr<SubscriberImpl> CreateSubscriber(const TopicInfo& topic) = 0;

 private:
  bool reliable_all_ = false;
};

// Creates a bus of options.backend; throws std::runtime_error if that backend was not built or
// the vendor fails to start.
std::unique_ptr<Bus> MakeBus(const BusOptions& options);

// True if `address` is an IPv4 loopback address (127.x.y.z).
bool IsLoopbackAddress(std::string_view address);
// The unicast discovery peers for `options` (see BusOptions::peers).
std::vector<std::string> EffectivePeers(const BusOptions& options);

}  // namespace datri::bus
