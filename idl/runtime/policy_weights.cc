#include "idl/runtime/policy_weights.h"

#include <algorithm>
#include <cmath>

namespace datri::runtime {
namespace {

WeightsCheck Refuse(WeightsVerdict v, std::string why) {
  WeightsCheck c;
  c.verdict = v;
  c.why = std::move(why);
  return c;
}

agents::PolicyTensor* Find(agents::PolicyFile& f, const std::string& name) {
  for (agents::PolicyTensor& t : f.tensors)
    if (t.name == name) return &t;
  return nullptr;
}

}  // namespace

WeightsCheck CheckPolicyWeights(const agents::PolicyFile& held, const bus::PolicyWeights& w) {
  const std::string v = "PolicyWeights v" + std::to_string(w.version);
  const auto held_version = static_cast<std::uint64_t>(std::max<std::int64_t>(held.policy_version, 0));
  if (w.version < held_version)
    return Refuse(WeightsVerdict::kOlder,
                  v + ": older than the held version " + std::to_string(held_version));
  WeightsCheck c;
  c.file = held;
  for (const bus::Tensor& t : w.tensors) {
    agents::PolicyTensor* p = Find(c.file, t.name);
    if (p == nullptr) return Refuse(WeightsVerdict::kUnknownTensor, v + ": unknown tensor " + t.name);
    if (p->data.size() != t.data.size())
      return Refuse(WeightsVerdict::kWrongShape,
                    v + ": tensor " + t.name + " has " + std::to_string(t.data.size()) +
                        " values, the policy's " + std::to_string(p->data.size()));
    for (std::size_t i = 0; i < t.data.size(); ++i)
      if (!std::isfinite(t.data[i]))
        return Refuse(WeightsVerdict::kNonFinite,
                      v + ": tensor " + t.name + " has a non-finite value at index " +
                          std::to_string(i));
    p->data = t.data;
  }
  if (w.version == held_version) {
    if (c.file.tensors == held.tensors) return Refuse(WeightsVerdict::kSame, "");
    return Refuse(WeightsVerdict::kVersionReused,
                  v + ": the held version with other weights (a version stands for one weight set)");
  }
  c.file.policy_version = static_cast<std::int64_t>(w.version);
  return c;
}

}  // namespace datri::runtime
