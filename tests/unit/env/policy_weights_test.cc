// The agent's check of received PolicyWeights (idl/runtime/policy_weights.h), by hand: only a
// newer version with the policy's tensor names, sizes and finite values is applied; the held
// version again is a no-op when the weights are the same and refused when they differ.
#include <gtest/gtest.h>

#include <limits>

#include "idl/runtime/policy_weights.h"

namespace datri::runtime {
namespace {

agents::PolicyFile Held() {
  agents::PolicyFile f;
  f.policy_version = 10;
  f.tensors = {{"head.weight", {2, 2}, {1, 2, 3, 4}}, {"log_std", {2}, {-1, -1}}};
  return f;
}

bus::PolicyWeights Weights(std::uint64_t version, std::vector<float> head) {
  bus::PolicyWeights w;
  w.version = version;
  bus::Tensor t;
  t.name = "head.weight";
  t.shape = {2, 2};
  t.data = std::move(head);
  w.tensors.push_back(t);
  return w;
}

TEST(PolicyWeightsCheck, ANewerWellFormedVersionIsAppliedTensorByTensor) {
  const WeightsCheck c = CheckPolicyWeights(Held(), Weights(11, {5, 6, 7, 8}));
  ASSERT_EQ(c.verdict, WeightsVerdict::kApply) << c.why;
  EXPECT_EQ(c.file.policy_version, 11);
  EXPECT_EQ(c.file.Tensor("head.weight").data, (std::vector<float>{5, 6, 7, 8}));
  EXPECT_EQ(c.file.Tensor("log_std").data, (std::vector<float>{-1, -1}));  // not in the sample
}

TEST(PolicyWeightsCheck, TheHeldVersionIsANoOpOrAReuse) {
  EXPECT_EQ(CheckPolicyWeights(Held(), Weights(10, {1, 2, 3, 4})).verdict, WeightsVerdict::kSame);
  const WeightsCheck reused = CheckPolicyWeights(Held(), Weights(10, {1, 2, 3, 5}));
  EXPECT_EQ(reused.verdict, WeightsVerdict::kVersionReused);
  EXPECT_NE(reused.why.find("v10"), std::string::npos) << reused.why;
}

TEST(PolicyWeightsCheck, OlderMalformedOrNonFiniteSamplesAreRefusedWithTheReason) {
  const WeightsCheck older = CheckPolicyWeights(Held(), Weights(9, {5, 6, 7, 8}));
  EXPECT_EQ(older.verdict, WeightsVerdict::kOlder);
  EXPECT_NE(older.why.find("held version 10"), std::string::npos) << older.why;

  EXPECT_EQ(CheckPolicyWeights(Held(), Weights(11, {5, 6, 7})).verdict,
            WeightsVerdict::kWrongShape);
  bus::PolicyWeights unknown = Weights(11, {5, 6, 7, 8});
  unknown.tensors[0].name = "gru.weight_hh";
  const WeightsCheck u = CheckPolicyWeights(Held(), unknown);
  EXPECT_EQ(u.verdict, WeightsVerdict::kUnknownTensor);
  EXPECT_NE(u.why.find("gru.weight_hh"), std::string::npos) << u.why;

  const float nan = std::numeric_limits<float>::quiet_NaN();
  const WeightsCheck n = CheckPolicyWeights(Held(), Weights(77777, {5, 6, nan, 8}));
  EXPECT_EQ(n.verdict, WeightsVerdict::kNonFinite);
  EXPECT_NE(n.why.find("index 2"), std::string::npos) << n.why;
  EXPECT_EQ(CheckPolicyWeights(Held(), Weights(12, {std::numeric_limits<float>::infinity(), 0, 0,
                                                    0}))
                .verdict,
            WeightsVerdict::kNonFinite);
}

}  // namespace
}  // namespace datri::runtime
