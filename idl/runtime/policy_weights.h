// The check of a PolicyWeights sample against the policy an agent holds, before it is applied.
// Any participant on the domain can publish PolicyWeights, and transient-local durability
// replays the last one to every late joiner, so a sample may be a re-publication, an older
// version, or forged (NaN weights with the right names and shapes froze training once).
// Versions only increase: one version number never stands for two weight sets.
#pragma once

#include <string>

#include "agents/core/policy_file.h"
#include "idl/messages.h"

namespace datri::runtime {

enum class WeightsVerdict {
  kApply,          // a newer version, well formed: `file` holds the updated policy
  kSame,           // the version and weights the agent holds (a re-publication): nothing to do
  kOlder,          // a version below the one held
  kVersionReused,  // the version held, with other weights
  kUnknownTensor,  // a tensor name the policy does not have
  kWrongShape,     // a tensor of another size than the policy's
  kNonFinite,      // a NaN or infinite value
};

struct WeightsCheck {
  WeightsVerdict verdict = WeightsVerdict::kApply;
  std::string why;            // for the log, empty for kApply and kSame
  agents::PolicyFile file;    // kApply: the held policy with the sample's tensors and version
};

WeightsCheck CheckPolicyWeights(const agents::PolicyFile& held, const bus::PolicyWeights& w);

}  // namespace datri::runtime
