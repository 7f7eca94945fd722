#include "idl/topics.h"

#include <array>
#include <stdexcept>
#include <string>

namespace datri::bus {
namespace {

// Up to this many agents (and link endpoints per side) per system.
constexpr int32_t kMaxAgents = 64;

constexpr TopicQos StateQos(int32_t depth, int32_t instances) {
  return {Reliability::kBestEffort, Durability::kVolatile, depth, instances, depth * instances,
          false};
}

// A table entry; whether the type has @key members is the IDL's word (MessageTraits::kKeyed).
constexpr TopicInfo Topic(std::string_view name, MessageType type, TopicQos qos) {
  const bool keyed = VisitMessageType(type, []<class T>(std::type_identity<T>) {
    return MessageTraits<T>::kKeyed;
  });
  return TopicInfo{name, type, keyed, qos};
}

constexpr std::array kTopics{
    // State topics: best-effort, keep-last (old state is worthless once a newer one exists).
    Topic(kTopicAgentState, MessageType::kAgentState, StateQos(4, kMaxAgents)),
    Topic(kTopicDetection, MessageType::kDetection, StateQos(4, kMaxAgents)),
    Topic(kTopicTargetState, MessageType::kTargetState, StateQos(4, 1)),
    Topic(kTopicTargetEstimate, MessageType::kTargetEstimate, StateQos(4, 1)),
    Topic(kTopicTargetTrack, MessageType::kTargetTrack, StateQos(4, 1)),
    Topic(kTopicLinkAgentState, MessageType::kLinkAgentState, StateQos(4, 512)),
    Topic(kTopicLinkDetection, MessageType::kLinkDetection, StateQos(4, 512)),
    Topic(kTopicLinkCleanAgentState, MessageType::kLinkAgentState, StateQos(4, 512)),
    Topic(kTopicLinkCleanDetection, MessageType::kLinkDetection, StateQos(4, 512)),
    // Control topics: reliable.
    // Episode: transient-local so a process that starts mid-episode learns the current one.
    Topic(kTopicEpisode, MessageType::kEpisode,
          {Reliability::kReliable, Durability::kTransientLocal, 4, 1, 4, false}),
    // Transition: per agent, deep enough for a few seconds of rollouts at 30 Hz.
    Topic(kTopicTransition, MessageType::kTransition,
          {Reliability::kReliable, Durability::kVolatile, 256, kMaxAgents, 256 * kMaxAgents,
           false}),
    // PolicyWeights: the last version is all that matters; late joiners get it.
    Topic(kTopicPolicyWeights, MessageType::kPolicyWeights,
          {Reliability::kReliable, Durability::kTransientLocal, 1, 1, 1, true}),
    // StepDone: lockstep barrier, one instance per receiver; reliable so no step is missed.
    Topic(kTopicStepDone, MessageType::kStepDone,
          {Reliability::kReliable, Durability::kVolatile, 64, 512, 64 * 512, false}),
    // ObserverReady: the last word per observer counts; the target may subscribe after it.
    Topic(kTopicObserverReady, MessageType::kObserverReady,
          {Reliability::kReliable, Durability::kTransientLocal, 1, kMaxAgents, kMaxAgents, false}),
    Topic(kTopicChannelStats, MessageType::kChannelStats,
          {Reliability::kReliable, Durability::kVolatile, 8, 1024, 8 * 1024, false}),
};

}  // namespace

std::string_view MessageTypeName(MessageType type) {
  return VisitMessageType(type, []<class T>(std::type_identity<T>) {
    return MessageTraits<T>::kName;
  });
}

std::span<const TopicInfo> TopicTable() { return kTopics; }

std::string LinkPartition(std::uint32_t dst) { return "dst-" + std::to_string(dst); }

const TopicInfo& FindTopic(std::string_view name) {
  for (const TopicInfo& t : kTopics) {
    if (t.name == name) return t;
  }
  std::string known;
  for (const TopicInfo& t : kTopics) {
    if (!known.empty()) known += ", ";
    known += t.name;
  }
  throw std::runtime_error("datri bus: unknown topic '" + std::string(name) +
                           "' (known topics: " + known + ")");
}

void CheckTopicType(const TopicInfo& topic, MessageType type) {
  if (topic.type != type) {
    throw std::runtime_error("datri bus: topic '" + std::string(topic.name) + "' carries " +
                             std::string(MessageTypeName(topic.type)) + ", not " +
                             std::string(MessageTypeName(type)));
  }
}

}  // namespace datri::bus
