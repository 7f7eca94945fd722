// One publisher / one subscriber on every topic of the table, each carrying a known sample, for
// the cross-vendor and cross-process tests.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "idl/bus.h"
#include "tests/conformance/samples.h"

namespace datri::bus::testing {

// The sample sent on topic number `index` of TopicTable(); PolicyWeights is large (256 kB) so
// that fragmentation is exercised across vendors.
template <class T>
T TopicSample(std::size_t index) {
  if constexpr (std::is_same_v<T, PolicyWeights>) {
    return MakePolicyWeights(static_cast<uint32_t>(index), 64 * 1024);
  } else {
    return MakeSample<T>(static_cast<uint32_t>(index));
  }
}

class AllTopicsPublisher {
 public:
  explicit AllTopicsPublisher(Bus& bus) {
    const auto table = TopicTable();
    for (std::size_t i = 0; i < table.size(); ++i) {
      VisitMessageType(table[i].type, [&]<class T>(std::type_identity<T>) {
        topics_.push_back(std::make_unique<Topic<T>>(bus, table[i], i));
      });
    }
  }
  // Publishes every topic's sample once; large reliable samples only every tenth call.
  void PublishAll() {
    for (auto& t : topics_) t->Publish(calls_);
    ++calls_;
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual void Publish(int call) = 0;
  };
  template <class T>
  struct Topic final : Base {
    Topic(Bus& bus, const TopicInfo& info, std::size_t index)
        : pub(bus.Publisher<T>(info.name)), sample(TopicSample<T>(index)) {}
    void Publish(int call) override {
      if (!std::is_same_v<T, PolicyWeights> || call % 10 == 0) pub.Publish(sample);
    }
    TopicPublisher<T> pub;
    T sample;
  };
  std::vector<std::unique_ptr<Base>> topics_;
  int calls_ = 0;
};

class AllTopicsSubscriber {
 public:
  explicit AllTopicsSubscriber(Bus& bus) {
    const auto table = TopicTable();
    for (std::size_t i = 0; i < table.size(); ++i) {
      VisitMessageType(table[i].type, [&]<class T>(std::type_identity<T>) {
        topics_.push_back(std::make_unique<Topic<T>>(bus, table[i], i));
      });
    }
  }
  // Takes what arrived; true once every topic received its sample field-for-field equal.
  bool Poll() {
    bool all = true;
    for (auto& t : topics_) all = t->Poll() && all;
    return all;
  }
  // Names of the topics not (correctly) received yet; also lists unequal samples.
  std::string Missing() const {
    std::string out;
    for (const auto& t : topics_) {
      if (!t->ok) out += " " + t->name + (t->mismatched ? "(mismatched sample)" : "");
    }
    return out;
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual bool Poll() = 0;
    std::string name;
    bool ok = false;
    bool mismatched = false;
  };
  template <class T>
  struct Topic final : Base {
    Topic(Bus& bus, const TopicInfo& info, std::size_t index)
        : sub(bus.Subscriber<T>(info.name)), expected(TopicSample<T>(index)) {
      name = std::string(info.name);
    }
    bool Poll() override {
      for (const T& m : sub.Take()) {
        if (m == expected) {
          ok = true;
        } else {
          mismatched = true;
        }
      }
      return ok && !mismatched;
    }
    TopicSubscriber<T> sub;
    T expected;
  };
  std::vector<std::unique_ptr<Base>> topics_;
};

}  // namespace datri::bus::testing
