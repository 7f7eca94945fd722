// In-process backend: per (domain, topic) fan-out to subscriber queues, guarded by mutexes.
// Semantics follow the topic table: keep-last depth per key value is approximated by a bound of
// max_samples per subscriber queue (oldest dropped), transient-local topics replay the last
// history_depth messages to new subscribers. Used by tests and the single-process mode.
#include <fnmatch.h>

#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "idl/backends.h"

namespace datri::bus {
namespace {

class QueueBase {
 public:
  explicit QueueBase(std::string partition) : partition_(std::move(partition)) {}
  virtual ~QueueBase() = default;
  virtual void Push(const std::shared_ptr<const void>& msg) = 0;
  // Whether a writer of `partition` reaches this reader (DDS: the reader's name may be a
  // pattern; the empty name is the default partition).
  bool Reaches(const std::string& partition) const {
    return partition_ == partition || fnmatch(partition_.c_str(), partition.c_str(), 0) == 0;
  }

 private:
  std::string partition_;
};

struct Retained {
  std::string partition;
  std::shared_ptr<const void> msg;
};

struct TopicEntry {
  std::vector<QueueBase*> queues;
  std::deque<Retained> retained;  // transient-local history
  int publishers = 0;
};

class Registry {
 public:
  static Registry& Get() {
    static Registry* r = new Registry();  // never destroyed: usable from static destructors
    return *r;
  }
  std::mutex mutex;
  std::map<std::pair<uint32_t, std::string>, TopicEntry> topics;
};

template <class T>
class InprocSubscriber final : public SubscriberImpl, QueueBase {
 public:
  InprocSubscriber(uint32_t domain, const TopicInfo& topic)
      : QueueBase(std::string(topic.partition)),
        key_(domain, std::string(topic.name)),
        capacity_(topic.qos.max_samples) {
    Registry& reg = Registry::Get();
    std::lock_guard lock(reg.mutex);
    TopicEntry& entry = reg.topics[key_];
    for (const auto& r : entry.retained)
      if (Reaches(r.partition)) Push(r.msg);
    entry.queues.push_back(this);
  }
  ~InprocSubscriber() override {
    Registry& reg = Registry::Get();
    std::lock_guard lock(reg.mutex);
    auto& queues = reg.topics[key_].queues;
    std::erase(queues, static_cast<QueueBase*>(this));
  }
  void Push(const std::shared_ptr<const void>& msg) override {
    std::shared_ptr<Waker> waker;
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::static_pointer_cast<const T>(msg));
      while (static_cast<int32_t>(queue_.size()) > capacity_) queue_.pop_front();
      waker = waker_;
    }
    cv_.notify_all();
    if (waker) waker->Notify();
  }
  void WakeOnData(std::shared_ptr<Waker> waker) override {
    std::lock_guard lock(mutex_);
    waker_ = std::move(waker);
  }
  void Take(void* out) override {
    auto* v = static_cast<std::vector<T>*>(out);
    std::lock_guard lock(mutex_);
    for (const auto& m : queue_) v->push_back(*m);
    queue_.clear();
  }
  bool WaitFor(std::chrono::nanoseconds timeout) override {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); });
  }
  int MatchedPublishers() const override {
    Registry& reg = Registry::Get();
    std::lock_guard lock(reg.mutex);
    return reg.topics[key_].publishers;
  }

 private:
  std::pair<uint32_t, std::string> key_;
  int32_t capacity_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<const T>> queue_;
  std::shared_ptr<Waker> waker_;
};

template <class T>
class InprocPublisher final : public PublisherImpl {
 public:
  InprocPublisher(uint32_t domain, const TopicInfo& topic)
      : key_(domain, std::string(topic.name)),
        partition_(topic.partition),
        retain_(topic.qos.durability == Durability::kTransientLocal ? topic.qos.history_depth : 0) {
    Registry& reg = Registry::Get();
    std::lock_guard lock(reg.mutex);
    ++reg.topics[key_].publishers;
  }
  ~InprocPublisher() override {
    Registry& reg = Registry::Get();
    std::lock_guard lock(reg.mutex);
    TopicEntry& entry = reg.topics[key_];
    --entry.publishers;
    // Like DDS transient-local: the history lives with the writer.
    if (entry.publishers == 0) entry.retained.clear();
  }
  void Publish(const void* msg) override {
    auto copy = std::make_shared<const T>(*static_cast<const T*>(msg));
    Registry& reg = Registry::Get();
    std::lock_guard lock(reg.mutex);
    TopicEntry& entry = reg.topics[key_];
    for (QueueBase* q : entry.queues)
      if (q->Reaches(partition_)) q->Push(copy);
    if (retain_ > 0) {
      entry.retained.push_back({partition_, copy});
      // The history is per writer in DDS; here per topic, so a writer counts only its own.
      int32_t own = 0;
      for (const auto& r : entry.retained) own += r.partition == partition_;
      for (auto it = entry.retained.begin(); own > retain_ && it != entry.retained.end();) {
        if (it->partition == partition_) {
          it = entry.retained.erase(it);
          --own;
        } else {
          ++it;
        }
      }
    }
  }
  int MatchedSubscribers() const override {
    Registry& reg = Registry::Get();
    std::lock_guard lock(reg.mutex);
    int n = 0;
    for (const QueueBase* q : reg.topics[key_].queues) n += q->Reaches(partition_);
    return n;
  }

 private:
  std::pair<uint32_t, std::string> key_;
  std::string partition_;
  int32_t retain_;
};

class InprocBus final : public Bus {
 public:
  explicit InprocBus(uint32_t domain) : domain_(domain) {}
  Backend backend() const override { return Backend::kInproc; }

 protected:
  std::unique_ptr<PublisherImpl> CreatePublisher(const TopicInfo& topic) override {
    return VisitMessageType(topic.type, [&]<class T>(std::type_identity<T>)
                                            -> std::unique_ptr<PublisherImpl> {
      return std::make_unique<InprocPublisher<T>>(domain_, topic);
    });
  }
  std::unique_ptr<SubscriberImpl> CreateSubscriber(const TopicInfo& topic) override {
    return VisitMessageType(topic.type, [&]<class T>(std::type_identity<T>)
                                            -> std::unique_ptr<SubscriberImpl> {
      return std::make_unique<InprocSubscriber<T>>(domain_, topic);
    });
  }

 private:
  uint32_t domain_;
};

}  // namespace

std::unique_ptr<Bus> MakeInprocBus(const BusOptions& options) {
  return std::make_unique<InprocBus>(options.domain_id);
}

}  // namespace datri::bus
