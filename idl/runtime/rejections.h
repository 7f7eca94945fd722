// Why a node refused a received message, and the per-reason counts every node keeps. A refused
// message is dropped and counted; the node goes on. The counts appear where the node reports:
// metrics.json (estimator), channel.json (channel), progress.jsonl (trainer), the log (agent,
// target), under the names of RejectReasonName.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace datri::runtime {

enum class RejectReason : std::uint8_t {
  kNone,                 // not refused
  kNonFinite,            // a NaN or infinite value (or a zoom <= 0)
  kFutureStamp,          // a stamp beyond the receiver's clock + tolerance (PlausibleStamp)
  kBadQuaternion,        // AgentState.q_WB is not a unit quaternion (UnitQuaternion)
  kBadId,                // an agent id outside [0, num_agents), or a link whose ids disagree
  kOtherEpisode,         // well formed, but of no episode the receiver is in or next to
  kBadStep,              // a step beyond the planned steps of its episode
  kForeignEpisode,       // an Episode message that is not from the target (kTargetNodeId)
  kInconsistentEpisode,  // an Episode message that does not follow the episodes seen so far
  kPolicyWeights,        // PolicyWeights that do not fit the acting policy
  kNoLogProb,            // a Transition without a log-probability (the action was not sampled)
  kUnknownVersion,       // a Transition of a policy version the trainer never published
  kBadSize,              // a Transition whose obs or global_state has the wrong size
  kActionRange,          // a Transition whose action lies outside [-1, 1]
  kForeignSource,        // a TargetState not from the target, PolicyWeights not from the trainer
  kCount
};

constexpr std::string_view RejectReasonName(RejectReason r) {
  constexpr std::array<std::string_view, static_cast<std::size_t>(RejectReason::kCount)> kNames{
      "none",           "non_finite",      "future_stamp",
      "bad_quaternion", "bad_id",          "other_episode",
      "bad_step",       "foreign_episode", "inconsistent_episode",
      "policy_weights", "no_log_prob",     "unknown_version",
      "bad_size",       "action_range",    "foreign_source"};
  return kNames[static_cast<std::size_t>(r)];
}

class RejectCounts {
 public:
  void Add(RejectReason r) { ++n_[static_cast<std::size_t>(r)]; }
  std::uint64_t operator[](RejectReason r) const { return n_[static_cast<std::size_t>(r)]; }
  std::uint64_t total() const {
    std::uint64_t t = 0;
    for (std::uint64_t c : n_) t += c;
    return t;
  }
  // Every reason counted at least once, by name (a JSON object as it stands).
  std::map<std::string, std::uint64_t> ByName() const {
    std::map<std::string, std::uint64_t> m;
    for (std::size_t r = 0; r < n_.size(); ++r)
      if (n_[r] > 0) m[std::string(RejectReasonName(static_cast<RejectReason>(r)))] = n_[r];
    return m;
  }
  // "future_stamp 3, bad_id 1" (empty when nothing was refused), for logs.
  std::string Summary() const {
    std::string s;
    for (const auto& [name, n] : ByName())
      s += (s.empty() ? "" : ", ") + name + " " + std::to_string(n);
    return s;
  }

 private:
  std::array<std::uint64_t, static_cast<std::size_t>(RejectReason::kCount)> n_{};
};

}  // namespace datri::runtime
