// StatsSender (channel/node/channel_node.h) on the in-process bus: batches leave its thread whole
// and in order, a batch not yet sent when the next comes is replaced by it, and the batch queued
// when the sender goes is sent before its destructor returns.
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "channel/node/channel_node.h"
#include "idl/bus.h"
#include "idl/topics.h"

namespace datri::channel {
namespace {

constexpr int kLinks = 272;  // 16 agents: 16 x 17 links

// Batch b: one sample per link, header.seq = b * kLinks + link.
std::vector<bus::ChannelStats> Batch(int b) {
  std::vector<bus::ChannelStats> batch(kLinks);
  for (int l = 0; l < kLinks; ++l) {
    batch[l].header.seq = static_cast<std::uint64_t>(b) * kLinks + l;
    batch[l].src_id = static_cast<std::uint32_t>(l / 17);
    batch[l].dst_id = static_cast<std::uint32_t>(l % 17);
    batch[l].sent = static_cast<std::uint64_t>(b);
  }
  return batch;
}

std::unique_ptr<bus::Bus> InprocBus(std::uint32_t domain) {
  bus::BusOptions o;
  o.backend = bus::Backend::kInproc;
  o.domain_id = domain;
  return bus::MakeBus(o);
}

TEST(StatsSender, SendsTheQueuedBatchWholeBeforeItGoes) {
  auto b = InprocBus(181);
  auto sub = b->Subscriber<bus::ChannelStats>(bus::kTopicChannelStats);
  {
    StatsSender sender(b->Publisher<bus::ChannelStats>(bus::kTopicChannelStats));
    sender.Send(Batch(7));
  }
  const std::vector<bus::ChannelStats> got = sub.Take();
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kLinks));
  for (int l = 0; l < kLinks; ++l) EXPECT_EQ(got[l].header.seq, 7u * kLinks + l) << "link " << l;
}

TEST(StatsSender, SendsWholeBatchesInOrderEndingWithTheLast) {
  auto b = InprocBus(182);
  auto sub = b->Subscriber<bus::ChannelStats>(bus::kTopicChannelStats);
  constexpr int kBatches = 20;  // 5440 samples: within the topic's 8192 a subscriber keeps
  {
    StatsSender sender(b->Publisher<bus::ChannelStats>(bus::kTopicChannelStats));
    for (int i = 0; i < kBatches; ++i) sender.Send(Batch(i));
  }
  const std::vector<bus::ChannelStats> got = sub.Take();
  ASSERT_FALSE(got.empty());
  ASSERT_EQ(got.size() % kLinks, 0u) << "a batch was cut";
  std::int64_t previous = -1;
  for (std::size_t g = 0; g < got.size() / kLinks; ++g) {
    const std::uint64_t batch = got[g * kLinks].sent;
    EXPECT_GT(static_cast<std::int64_t>(batch), previous) << "batches out of order";
    previous = static_cast<std::int64_t>(batch);
    for (int l = 0; l < kLinks; ++l)
      ASSERT_EQ(got[g * kLinks + l].header.seq, batch * kLinks + l) << "batch " << batch;
  }
  EXPECT_EQ(previous, kBatches - 1) << "the last batch was not sent";
}

}  // namespace
}  // namespace datri::channel
