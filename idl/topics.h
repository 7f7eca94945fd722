// The topic table: every topic of the system with its message type and QoS, in one place.
// Every backend builds its entities from this table, so all vendors and processes agree.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "idl/messages.h"

namespace datri::bus {

inline constexpr std::string_view kTopicAgentState = "datri/agent_state";      // raw, per agent
inline constexpr std::string_view kTopicDetection = "datri/detection";          // raw, per agent
inline constexpr std::string_view kTopicTargetState = "datri/target_state";     // ground truth
inline constexpr std::string_view kTopicTargetEstimate = "datri/target_estimate";
inline constexpr std::string_view kTopicTargetTrack = "datri/target_track";
inline constexpr std::string_view kTopicEpisode = "datri/episode";
inline constexpr std::string_view kTopicTransition = "datri/transition";
inline constexpr std::string_view kTopicPolicyWeights = "datri/policy_weights";
inline constexpr std::string_view kTopicChannelStats = "datri/channel_stats";
// Channel outputs: delayed copies addressed to one receiver (dst_id), noisy and clean paths.
inline constexpr std::string_view kTopicLinkAgentState = "datri/link/agent_state";
inline constexpr std::string_view kTopicLinkDetection = "datri/link/detection";
inline constexpr std::string_view kTopicLinkCleanAgentState = "datri/link_clean/agent_state";
inline constexpr std::string_view kTopicLinkCleanDetection = "datri/link_clean/detection";
// Lockstep mode only: the channel's end-of-step marker per receiver (StepDone).
inline constexpr std::string_view kTopicStepDone = "datri/lockstep/step_done";
// Lockstep mode only: an observer (datri-launch) is ready to miss nothing (ObserverReady).
inline constexpr std::string_view kTopicObserverReady = "datri/lockstep/observer_ready";

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };

struct TopicQos {
  Reliability reliability = Reliability::kBestEffort;
  Durability durability = Durability::kVolatile;
  int32_t history_depth = 1;   // keep-last depth per instance (key value) [samples], >= 1
  int32_t max_instances = 1;   // resource limit: distinct key values held [count]
  int32_t max_samples = 1;     // resource limit: samples held in total, >= depth * instances
  bool large_data = false;     // messages of 100 kB and more (Fast DDS: asynchronous publishing)
};

struct TopicInfo {
  std::string_view name;
  MessageType type;
  bool keyed;  // the type has @key fields
  TopicQos qos;
  // The DDS partition of an endpoint (empty: the default one). Writers and readers meet only
  // within a partition; a reader's name may be a pattern ('*', '?'). Set per endpoint by
  // Bus::Publisher / Bus::Subscriber, never in the table.
  std::string_view partition{};
};

// The partition of the channel's packets for one receiver (an agent id or the estimator's id):
// each receiver reads only its own links instead of every link of the team and dropping the
// others (at C = 16 that is 16 of 17 deliveries of every packet).
std::string LinkPartition(std::uint32_t dst);
// Every receiver's link partition, for observers (a reader's pattern).
inline constexpr std::string_view kEveryLinkPartition = "dst-*";

// All topics, in a fixed order.
std::span<const TopicInfo> TopicTable();

// The entry of `name`; throws std::runtime_error naming the topic (and the known ones) if unknown.
const TopicInfo& FindTopic(std::string_view name);

// Throws std::runtime_error if `topic` does not carry `type`.
void CheckTopicType(const TopicInfo& topic, MessageType type);

}  // namespace datri::bus
