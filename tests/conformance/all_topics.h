// One publisher / one subscriber on every topic of the table, each carrying a known sample, for
// the cross-vendor and cross-process tests.
#pragma once

#include <chrono>
#include <cstdio>
#include <thread>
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

// The peer process of the cross-process tests: "pub" publishes every topic's sample until the
// timeout; "sub" returns 0 once every sample arrived intact, 1 on timeout (naming what is
// missing), 2 for an unknown role. `label` prefixes the messages.
inline int RunAllTopicsPeer(Bus& bus, const std::string& role, long timeout_ms,
                            const std::string& label) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  if (role == "pub") {
    AllTopicsPublisher pub(bus);
    while (std::chrono::steady_clock::now() < deadline) {
      pub.PublishAll();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return 0;
  }
  if (role == "sub") {
    AllTopicsSubscriber sub(bus);
    while (std::chrono::steady_clock::now() < deadline) {
      if (sub.Poll()) {
        std::printf("%s: all topics received\n", label.c_str());
        return 0;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::fprintf(stderr, "%s: missing:%s\n", label.c_str(), sub.Missing().c_str());
    return 1;
  }
  std::fprintf(stderr, "unknown role '%s'\n", role.c_str());
  return 2;
}

}  // namespace datri::bus::testing
