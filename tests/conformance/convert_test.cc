// Conversion between application structs and each vendor's generated types: app -> vendor -> app
// must give back an equal struct for every type, with spot checks of the vendor side and (Fast
// DDS) a pass through the CDR serializer in between.
#include <gtest/gtest.h>

#include "tests/conformance/samples.h"

#ifdef DATRI_TEST_FASTDDS
#include <fastdds/rtps/common/SerializedPayload.h>

#include "idl/fastdds/convert.h"
#endif
#ifdef DATRI_TEST_CYCLONEDDS
#include "idl/cyclonedds/convert.h"
#endif

namespace datri::bus::testing {
namespace {

#ifdef DATRI_TEST_FASTDDS
template <class T>
void FastRoundTrip(const T& in) {
  typename fastdds::VendorType<T>::type v;
  fastdds::ToVendor(in, &v);
  typename fastdds::VendorType<T>::PubSubType pubsub;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(pubsub.getSerializedSizeProvider(&v)());
  ASSERT_TRUE(pubsub.serialize(&v, &payload));
  typename fastdds::VendorType<T>::type back_v;
  ASSERT_TRUE(pubsub.deserialize(&payload, &back_v));
  T out;
  fastdds::FromVendor(back_v, &out);
  EXPECT_TRUE(out == in) << MessageTraits<T>::kName;
}

TEST(FastDdsConvert, EveryTypeRoundTripsThroughCdr) {
  for (uint32_t i : {0u, 1u, 7u}) {
    FastRoundTrip(MakeAgentState(i));
    FastRoundTrip(MakeTargetState(i));
    FastRoundTrip(MakeDetection(i));
    FastRoundTrip(MakeTargetEstimate(i));
    FastRoundTrip(MakeTargetTrack(i));
    FastRoundTrip(MakeEpisode(i));
    FastRoundTrip(MakeTransition(i));
    FastRoundTrip(MakePolicyWeights(i, 5000));
    FastRoundTrip(MakeChannelStats(i));
    FastRoundTrip(MakeStepDone(i));
    FastRoundTrip(MakeObserverReady(i));
    FastRoundTrip(MakeLinkAgentState(i));
    FastRoundTrip(MakeLinkDetection(i));
  }
}

TEST(FastDdsConvert, VendorFieldsMatchApplicationFields) {
  const Detection d = MakeDetection(3);
  ::datri::Detection v;
  fastdds::ToVendor(d, &v);
  EXPECT_EQ(v.header().seq(), d.header.seq);
  EXPECT_EQ(v.header().gen_time_ns(), d.header.gen_time_ns);
  EXPECT_EQ(v.agent_id(), 3u);
  EXPECT_EQ(v.R_WC()[5], d.R_WC[5]);
  EXPECT_EQ(v.cy(), d.cy);
  const PolicyWeights w = MakePolicyWeights(2, 100);
  ::datri::PolicyWeights vw;
  fastdds::ToVendor(w, &vw);
  ASSERT_EQ(vw.tensors().size(), 3u);
  EXPECT_EQ(vw.tensors()[1].name(), "head.bias");
  EXPECT_EQ(vw.tensors()[0].data()[7], w.tensors[0].data[7]);
  EXPECT_EQ(vw.config_hash(), w.config_hash);
}

TEST(FastDdsConvert, AoiBeyondIdlBoundIsRejected) {
  TargetEstimate e = MakeTargetEstimate(0);
  e.aoi_ns.assign(kMaxAoiEntries + 1, 1);
  ::datri::TargetEstimate v;
  EXPECT_THROW(fastdds::ToVendor(e, &v), std::runtime_error);
}
#endif

#ifdef DATRI_TEST_CYCLONEDDS
template <class T>
void CycloneRoundTrip(const T& in) {
  typename cyclonedds::VendorType<T>::type v{};
  cyclonedds::Scratch scratch;
  cyclonedds::ToVendor(in, &v, &scratch);
  T out;
  cyclonedds::FromVendor(v, &out);
  EXPECT_TRUE(out == in) << MessageTraits<T>::kName;
}

TEST(CycloneDdsConvert, EveryTypeRoundTrips) {
  for (uint32_t i : {0u, 1u, 7u}) {
    CycloneRoundTrip(MakeAgentState(i));
    CycloneRoundTrip(MakeTargetState(i));
    CycloneRoundTrip(MakeDetection(i));
    CycloneRoundTrip(MakeTargetEstimate(i));
    CycloneRoundTrip(MakeTargetTrack(i));
    CycloneRoundTrip(MakeEpisode(i));
    CycloneRoundTrip(MakeTransition(i));
    CycloneRoundTrip(MakePolicyWeights(i, 5000));
    CycloneRoundTrip(MakeChannelStats(i));
    CycloneRoundTrip(MakeStepDone(i));
    CycloneRoundTrip(MakeObserverReady(i));
    CycloneRoundTrip(MakeLinkAgentState(i));
    CycloneRoundTrip(MakeLinkDetection(i));
  }
}

TEST(CycloneDdsConvert, VendorFieldsMatchApplicationFields) {
  const Transition t = MakeTransition(5);
  datri_Transition v{};
  cyclonedds::Scratch scratch;
  cyclonedds::ToVendor(t, &v, &scratch);
  EXPECT_EQ(v.header.source_id, t.header.source_id);
  EXPECT_EQ(v.obs._length, t.obs.size());
  EXPECT_EQ(v.obs._buffer[10], t.obs[10]);
  EXPECT_FALSE(v.obs._release);
  EXPECT_EQ(v.action[6], t.action[6]);
  EXPECT_EQ(v.global_state._length, t.global_state.size());
  const PolicyWeights w = MakePolicyWeights(2, 100);
  datri_PolicyWeights vw{};
  cyclonedds::ToVendor(w, &vw, &scratch);
  ASSERT_EQ(vw.tensors._length, 3u);
  EXPECT_STREQ(vw.tensors._buffer[1].name, "head.bias");
  EXPECT_EQ(vw.tensors._buffer[0].shape._buffer[0], 16);
  EXPECT_EQ(vw.tensors._buffer[2].data._length, 0u);
}

TEST(CycloneDdsConvert, AoiBeyondIdlBoundIsRejected) {
  TargetEstimate e = MakeTargetEstimate(0);
  e.aoi_ns.assign(kMaxAoiEntries + 1, 1);
  datri_TargetEstimate v{};
  cyclonedds::Scratch scratch;
  EXPECT_THROW(cyclonedds::ToVendor(e, &v, &scratch), std::runtime_error);
  e.aoi_ns.assign(kMaxAoiEntries, 1);  // at the bound: accepted
  EXPECT_NO_THROW(cyclonedds::ToVendor(e, &v, &scratch));
}
#endif

TEST(Samples, AreNonTrivialAndDistinct) {
  // Guards the round-trip tests: equal samples would hide swapped fields.
  EXPECT_NE(MakeAgentState(0), MakeAgentState(1));
  EXPECT_NE(MakeAgentState(1).p_W[0], MakeAgentState(1).p_W[1]);
  EXPECT_NE(MakeDetection(1).fx, MakeDetection(1).fy);
  EXPECT_NE(MakeHeader(1).seq >> 32, 0u);
}

}  // namespace
}  // namespace datri::bus::testing
