#include "idl/runtime/episode_gate.h"

#include "idl/runtime/node_support.h"

namespace datri::runtime {

namespace {
// The same episode: what the target decides once, at its first start.
bool SameEpisode(const bus::Episode& a, const bus::Episode& b) {
  return a.episode_id == b.episode_id && a.seed == b.seed &&
         a.curriculum_level == b.curriculum_level && a.num_agents == b.num_agents;
}
}  // namespace

EpisodeGate::EpisodeGate(const Scenario& s)
    : num_agents_(static_cast<std::uint32_t>(s.env.num_agents)),
      episodes_(static_cast<std::uint32_t>(s.system.episodes)),
      base_seed_(s.system.seed),
      level_(s.system.curriculum_level) {}

RejectReason EpisodeGate::Check(const bus::Episode& ep, std::int64_t now_ns) {
  if (ep.header.source_id != kTargetNodeId) return RejectReason::kForeignEpisode;
  if (!PlausibleWallStamp(ep.header.gen_time_ns, now_ns) ||
      !PlausibleWallStamp(ep.start_time_ns, now_ns))
    return RejectReason::kFutureStamp;
  // Every process derives the episode's parameters from the same scenario (EpisodeStartMsg).
  if (ep.num_agents != num_agents_ || ep.episode_id >= episodes_ ||
      ep.seed != EpisodeSeed(base_seed_, ep.episode_id) || ep.curriculum_level != level_)
    return RejectReason::kInconsistentEpisode;
  switch (static_cast<bus::EpisodePhase>(ep.phase)) {
    case bus::EpisodePhase::kStart:
      return CheckStart(ep);
    case bus::EpisodePhase::kEnd:
      return CheckEnd(ep);
  }
  return RejectReason::kInconsistentEpisode;
}

RejectReason EpisodeGate::CheckStart(const bus::Episode& ep) {
  const bool open = current_ && !ended_;
  if (open && ep.episode_id == current_->episode_id) {
    // The master moved the start of the open episode: nothing else may change.
    if (!SameEpisode(ep, *current_) || ep.steps != current_->steps)
      return RejectReason::kInconsistentEpisode;
    current_->start_time_ns = ep.start_time_ns;
    return RejectReason::kNone;
  }
  if (open || (current_ && ep.episode_id != current_->episode_id + 1))
    return RejectReason::kInconsistentEpisode;
  current_ = ep;
  ended_ = false;
  return RejectReason::kNone;
}

RejectReason EpisodeGate::CheckEnd(const bus::Episode& ep) {
  if (!current_ || ended_ || !SameEpisode(ep, *current_) || ep.steps > current_->steps)
    return RejectReason::kInconsistentEpisode;
  ended_ = true;
  return RejectReason::kNone;
}

}  // namespace datri::runtime
