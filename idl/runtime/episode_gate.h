// Which Episode messages a node follows. The target announces episodes 0, 1, ... in order, each a
// start (possibly repeated with a later start_time_ns when readiness came late) and then an end.
// A message that is not from the target's id, or does not continue that sequence, is refused: one
// forged start or end would otherwise end the run, or an episode, early for every receiver.
#pragma once

#include <cstdint>
#include <optional>

#include "idl/messages.h"
#include "idl/runtime/rejections.h"
#include "idl/runtime/scenario.h"

namespace datri::runtime {

class EpisodeGate {
 public:
  explicit EpisodeGate(const Scenario& s);
  // kNone when `ep` (received at wall time now_ns) continues the episodes accepted so far, and
  // then records it; otherwise why it is refused:
  //   kForeignEpisode       header.source_id is not kTargetNodeId;
  //   kFutureStamp          its header or start time lies beyond now_ns + the tolerance;
  //   kInconsistentEpisode  not the scenario's episode (num_agents, an id below system.episodes,
  //                         the seed EpisodeSeed gives that id, system.curriculum_level), an
  //                         unknown phase; a start while another episode is open, or for an id
  //                         other than the last one + 1; a repeated start that changes more than
  //                         the start time; an end for an episode that is not the open one, or
  //                         with more steps than it planned.
  RejectReason Check(const bus::Episode& ep, std::int64_t now_ns);

 private:
  RejectReason CheckStart(const bus::Episode& ep);
  RejectReason CheckEnd(const bus::Episode& ep);

  const std::uint32_t num_agents_;
  const std::uint32_t episodes_;
  const std::uint64_t base_seed_;        // system.seed
  const double level_;                   // system.curriculum_level
  std::optional<bus::Episode> current_;  // the last start accepted
  bool ended_ = false;                   // its end accepted
};

}  // namespace datri::runtime
