// Cyclone DDS 0.10 backend (C API).
//
// Configuration: BusOptions::profile_file (a Cyclone XML file) if set; else, if CYCLONEDDS_URI is
// set in the environment, Cyclone's own configuration; else a built-in configuration string that
// restricts Cyclone to BusOptions::interface (Cyclone otherwise picks a non-loopback interface) and
// adds the unicast discovery peers of EffectivePeers() (loopback has no multicast on Linux).
// Writers use XCDR1 (the types are @final), the only representation Fast DDS 2.9 interoperates on.
//
// DDS Security (BusOptions::security): the builtin plugins as participant QoS properties, which
// take precedence over a configuration's <Security> section. The plugins are the libraries found
// when datri was configured (DATRI_CYCLONEDDS_SECURITY_DIR: Debian keeps them out of the loader's
// path, in libddsc0debian/).
#include <dds/dds.h>

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "idl/backends.h"
#include "idl/cyclonedds/convert.h"

namespace datri::bus {
namespace {

[[noreturn]] void Fail(const std::string& what, dds_return_t rc) {
  throw std::runtime_error("datri bus (cyclonedds): " + what + ": " + dds_strretcode(rc));
}

std::string EscapeXml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string BuiltinConfig(const BusOptions& options) {
  std::string xml = "<CycloneDDS><Domain id=\"any\"><General>";
  if (!options.interface.empty()) {
    xml += "<Interfaces><NetworkInterface address=\"" + EscapeXml(options.interface) +
           "\"/></Interfaces>";
  }
  // Loopback has no multicast on Linux: say so instead of letting Cyclone discover it.
  // Elsewhere multicast serves discovery only and data goes unicast: Fast DDS 2.9 aborts
  // (OutputTrafficManager assertion) when it sends to Cyclone's multicast data locators, which
  // mixed-vendor LANs and containers hit.
  if (IsLoopbackAddress(options.interface)) xml += "<AllowMulticast>false</AllowMulticast>";
  else xml += "<AllowMulticast>spdp</AllowMulticast>";
  xml += "</General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>";
  const std::vector<std::string> peers = EffectivePeers(options);
  if (!peers.empty()) {
    xml += "<Peers>";
    for (const std::string& p : peers) xml += "<Peer address=\"" + EscapeXml(p) + "\"/>";
    xml += "</Peers>";
  }
  xml += "</Discovery></Domain></CycloneDDS>";
  return xml;
}

// One explicitly created Cyclone domain per domain id, shared by the buses of this process.
class DomainRegistry {
 public:
  static DomainRegistry& Get() {
    static DomainRegistry* r = new DomainRegistry();
    return *r;
  }
  // Returns true if a domain entity was created/reused (config applies), false if the default
  // (environment) configuration is used.
  void Acquire(const BusOptions& options) {
    std::lock_guard lock(mutex_);
    Entry& e = domains_[options.domain_id];
    if (e.count++ > 0) return;
    std::string config;
    if (!options.profile_file.empty()) {
      config = "file://" + options.profile_file;
    } else if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != '\0') {
      return;  // participant creation picks up CYCLONEDDS_URI
    } else {
      config = BuiltinConfig(options);
    }
    const dds_entity_t d = dds_create_domain(options.domain_id, config.c_str());
    if (d < 0) {
      --e.count;
      Fail("cannot create domain " + std::to_string(options.domain_id) + " with configuration '" +
               config + "'",
           d);
    }
    e.handle = d;
  }
  void Release(uint32_t domain_id) {
    std::lock_guard lock(mutex_);
    Entry& e = domains_[domain_id];
    if (--e.count == 0 && e.handle > 0) {
      dds_delete(e.handle);
      e.handle = 0;
    }
  }

 private:
  struct Entry {
    int count = 0;
    dds_entity_t handle = 0;
  };
  std::mutex mutex_;
  std::map<uint32_t, Entry> domains_;
};

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// `library` (e.g. "auth") of the builtin security plugins, by its full path.
std::string SecurityPlugin(const std::string& library) {
  const std::string dir = DATRI_CYCLONEDDS_SECURITY_DIR;
  if (dir.empty()) {
    throw std::runtime_error("datri bus (cyclonedds): DDS Security is on but Cyclone's security "
                             "plugins (libdds_security_*.so) were not found when datri was "
                             "configured");
  }
  return dir + "/libdds_security_" + library + ".so";
}

std::string FileUri(const std::string& path) { return "file:" + path; }

// The builtin plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC) with the files of `security`.
void SetSecurityProperties(const SecurityOptions& security, dds_qos_t* qos) {
  const SecurityFiles f = ResolveSecurityFiles(security);
  const auto plugin = [qos](const char* prefix, const std::string& library, const char* init,
                            const char* finalize) {
    const std::string p = prefix;
    dds_qset_prop(qos, (p + "library.path").c_str(), SecurityPlugin(library).c_str());
    dds_qset_prop(qos, (p + "library.init").c_str(), init);
    dds_qset_prop(qos, (p + "library.finalize").c_str(), finalize);
  };
  plugin("dds.sec.auth.", "auth", "init_authentication", "finalize_authentication");
  plugin("dds.sec.access.", "ac", "init_access_control", "finalize_access_control");
  plugin("dds.sec.crypto.", "crypto", "init_crypto", "finalize_crypto");
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", FileUri(f.identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", FileUri(f.certificate).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", FileUri(f.private_key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", FileUri(f.permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", FileUri(f.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", FileUri(f.permissions).c_str());
}

// Null (the domain's defaults) unless security is on.
QosPtr ParticipantQos(const BusOptions& options) {
  if (!options.security.enabled) return nullptr;
  QosPtr qos(dds_create_qos());
  SetSecurityProperties(options.security, qos.get());
  return qos;
}

class Context {
 public:
  explicit Context(const BusOptions& options) : domain_id_(options.domain_id) {
    const QosPtr qos = ParticipantQos(options);
    DomainRegistry::Get().Acquire(options);
    participant_ = dds_create_participant(options.domain_id, qos.get(), nullptr);
    if (participant_ < 0) {
      const dds_return_t rc = participant_;
      DomainRegistry::Get().Release(domain_id_);
      Fail("cannot create a participant on domain " + std::to_string(options.domain_id) +
               (options.security.enabled
                    ? " (DDS Security is on: are the certificate, key, governance and "
                      "permissions of '" + options.security.identity + "' in '" +
                      options.security.dir + "' valid and signed by its ca.pem?)"
                    : std::string()),
           rc);
    }
    if (options.security.enabled) {
      access_hint_ = " (DDS Security: do the permissions of '" + options.security.identity +
                     "' allow it?)";
    }
  }
  // Appended to the error of a refused writer or reader: access control refuses them.
  const std::string& access_hint() const { return access_hint_; }
  ~Context() {
    dds_delete(participant_);
    DomainRegistry::Get().Release(domain_id_);
  }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  dds_entity_t participant() const { return participant_; }

 private:
  uint32_t domain_id_;
  dds_entity_t participant_ = 0;
  std::string access_hint_;
};

QosPtr MakeQos(const TopicQos& q) {
  QosPtr qos(dds_create_qos());
  dds_qset_reliability(qos.get(),
                       q.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                               : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(qos.get(), q.durability == Durability::kTransientLocal
                                     ? DDS_DURABILITY_TRANSIENT_LOCAL
                                     : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, q.history_depth);
  // Cyclone hands late joiners of a transient-local writer what its durability service keeps
  // (keep-last 1 by default), not the writer's history: keep as deep a history for them.
  if (q.durability == Durability::kTransientLocal)
    dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, q.history_depth,
                                q.max_samples, q.max_instances, q.history_depth);
  dds_qset_resource_limits(qos.get(), q.max_samples, q.max_instances, q.history_depth);
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos.get(), 1, &xcdr1);
  return qos;
}

// A topic entity plus the reader or writer made on it.
class Endpoint {
 public:
  template <class T>
  Endpoint(std::shared_ptr<Context> ctx, const TopicInfo& info, std::type_identity<T>)
      : ctx_(std::move(ctx)), name_(info.name) {
    topic_ = dds_create_topic(ctx_->participant(), cyclonedds::VendorType<T>::Descriptor(),
                              name_.c_str(), nullptr, nullptr);
    if (topic_ < 0) Fail("cannot create topic '" + name_ + "'" + ctx_->access_hint(), topic_);
  }
  ~Endpoint() {
    if (entity_ > 0) dds_delete(entity_);
    if (own_parent_ > 0) dds_delete(own_parent_);
    dds_delete(topic_);
  }
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

 protected:
  // The parent of the writer or reader: the participant, or in a partition a publisher or
  // subscriber of its own (partitions are their QoS), deleted with the endpoint.
  dds_entity_t Parent(const TopicInfo& info, bool writer) {
    if (info.partition.empty()) return ctx_->participant();
    QosPtr qos(dds_create_qos());
    const std::string partition(info.partition);
    dds_qset_partition1(qos.get(), partition.c_str());
    own_parent_ = writer ? dds_create_publisher(ctx_->participant(), qos.get(), nullptr)
                         : dds_create_subscriber(ctx_->participant(), qos.get(), nullptr);
    if (own_parent_ < 0) {
      const dds_return_t rc = own_parent_;
      own_parent_ = 0;
      Fail("cannot create a " + std::string(writer ? "publisher" : "subscriber") +
               " in partition '" + partition + "'",
           rc);
    }
    return own_parent_;
  }

  std::shared_ptr<Context> ctx_;
  std::string name_;
  dds_entity_t topic_ = 0;
  dds_entity_t entity_ = 0;
  dds_entity_t own_parent_ = 0;
};

template <class T>
class CyclonePublisher final : public PublisherImpl, Endpoint {
 public:
  CyclonePublisher(std::shared_ptr<Context> ctx, const TopicInfo& info)
      : Endpoint(std::move(ctx), info, std::type_identity<T>{}) {
    auto qos = MakeQos(info.qos);
    entity_ = dds_create_writer(Parent(info, true), topic_, qos.get(), nullptr);
    if (entity_ < 0) {
      const dds_return_t rc = entity_;
      entity_ = 0;
      dds_delete(topic_);
      topic_ = 0;
      Fail("cannot create a writer on '" + name_ + "'" + ctx_->access_hint(), rc);
    }
  }
  void Publish(const void* msg) override {
    typename cyclonedds::VendorType<T>::type sample{};
    cyclonedds::ToVendor(*static_cast<const T*>(msg), &sample, &scratch_);
    const dds_return_t rc = dds_write(entity_, &sample);
    if (rc != DDS_RETCODE_OK) Fail("write on '" + name_ + "' failed", rc);
  }
  int MatchedSubscribers() const override {
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(entity_, &st);
    return static_cast<int>(st.current_count);
  }

 private:
  cyclonedds::Scratch scratch_;
};

template <class T>
class CycloneSubscriber final : public SubscriberImpl, Endpoint {
 public:
  CycloneSubscriber(std::shared_ptr<Context> ctx, const TopicInfo& info)
      : Endpoint(std::move(ctx), info, std::type_identity<T>{}) {
    auto qos = MakeQos(info.qos);
    entity_ = dds_create_reader(Parent(info, false), topic_, qos.get(), nullptr);
    if (entity_ < 0) {
      const dds_return_t rc = entity_;
      entity_ = 0;
      dds_delete(topic_);
      topic_ = 0;
      Fail("cannot create a reader on '" + name_ + "'" + ctx_->access_hint(), rc);
    }
    condition_ = dds_create_readcondition(entity_, DDS_ANY_STATE);
    waitset_ = dds_create_waitset(ctx_->participant());
    if (condition_ < 0 || waitset_ < 0 || dds_waitset_attach(waitset_, condition_, 0) < 0) {
      Fail("cannot create a waitset on '" + name_ + "'", condition_ < 0 ? condition_ : waitset_);
    }
  }
  ~CycloneSubscriber() override {
    // Returns once a callback in progress is done, so the waker outlives every Notify.
    if (waker_) dds_set_listener(entity_, nullptr);
    if (waitset_ > 0) dds_delete(waitset_);
  }

  void Take(void* out) override {
    auto* v = static_cast<std::vector<T>*>(out);
    constexpr int kBatch = 64;
    void* samples[kBatch];
    dds_sample_info_t infos[kBatch];
    for (;;) {
      samples[0] = nullptr;  // null first pointer: Cyclone loans its buffers
      const dds_return_t n = dds_take(entity_, samples, infos, kBatch, kBatch);
      if (n < 0) Fail("take on '" + name_ + "' failed", n);
      if (n == 0) break;
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        T msg;
        cyclonedds::FromVendor(*static_cast<const typename cyclonedds::VendorType<T>::type*>(
                                   samples[i]),
                               &msg);
        v->push_back(std::move(msg));
      }
      dds_return_loan(entity_, samples, n);
      if (n < kBatch) break;
    }
  }
  bool WaitFor(std::chrono::nanoseconds timeout) override {
    const dds_return_t rc =
        dds_waitset_wait(waitset_, nullptr, 0, std::max<int64_t>(0, timeout.count()));
    if (rc < 0) Fail("wait on '" + name_ + "' failed", rc);
    return rc > 0;
  }
  void WakeOnData(std::shared_ptr<Waker> waker) override {
    waker_ = std::move(waker);
    dds_listener_t* l = dds_create_listener(waker_.get());
    dds_lset_data_available(l, [](dds_entity_t, void* arg) { static_cast<Waker*>(arg)->Notify(); });
    const dds_return_t rc = dds_set_listener(entity_, l);
    dds_delete_listener(l);
    if (rc < 0) Fail("cannot set a listener on '" + name_ + "'", rc);
  }
  int MatchedPublishers() const override {
    dds_subscription_matched_status_t st{};
    dds_get_subscription_matched_status(entity_, &st);
    return static_cast<int>(st.current_count);
  }

 private:
  dds_entity_t condition_ = 0;
  dds_entity_t waitset_ = 0;
  std::shared_ptr<Waker> waker_;
};

class CycloneDdsBus final : public Bus {
 public:
  explicit CycloneDdsBus(const BusOptions& options) : ctx_(std::make_shared<Context>(options)) {}
  Backend backend() const override { return Backend::kCycloneDds; }

 protected:
  std::unique_ptr<PublisherImpl> CreatePublisher(const TopicInfo& topic) override {
    return VisitMessageType(topic.type, [&]<class T>(std::type_identity<T>)
                                            -> std::unique_ptr<PublisherImpl> {
      return std::make_unique<CyclonePublisher<T>>(ctx_, topic);
    });
  }
  std::unique_ptr<SubscriberImpl> CreateSubscriber(const TopicInfo& topic) override {
    return VisitMessageType(topic.type, [&]<class T>(std::type_identity<T>)
                                            -> std::unique_ptr<SubscriberImpl> {
      return std::make_unique<CycloneSubscriber<T>>(ctx_, topic);
    });
  }

 private:
  std::shared_ptr<Context> ctx_;
};

}  // namespace

std::unique_ptr<Bus> MakeCycloneDdsBus(const BusOptions& options) {
  return std::make_unique<CycloneDdsBus>(options);
}

}  // namespace datri::bus
