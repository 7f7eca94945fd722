// Helper process of the DDS Security test: one participant, secured or not, that writes or reads
// datri/target_state for a while and says what happened on stdout.
//   datri_security_peer pub <backend> <domain> <dir|-> <identity> <seconds> <tag>
//       publishes TargetState samples with header.source_id = tag every 50 ms
//   datri_security_peer sub <backend> <domain> <dir|-> <identity> <seconds>
//       counts the samples it receives per tag
// `-` as dir: no DDS Security. Output lines (parsed by security_test.cc):
//   participant refused: <why>     exit 4 (the secured participant could not be created)
//   writer refused: <why>          exit 3 (access control refused the writer)
//   published <n>                  pub
//   tag <t> <count>                sub, one line per tag received
//   matched <max>                  the most matched readers (pub) or writers (sub) seen
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "idl/bus.h"

namespace datri::bus {
namespace {

using Clock = std::chrono::steady_clock;

struct Args {
  std::string role;
  BusOptions options;
  double seconds = 0.0;
  uint32_t tag = 0;
};

int Publish(Bus& bus, const Args& args) {
  std::unique_ptr<TopicPublisher<TargetState>> pub;
  try {
    pub = std::make_unique<TopicPublisher<TargetState>>(
        bus.Publisher<TargetState>(kTopicTargetState));
  } catch (const std::exception& e) {
    std::printf("writer refused: %s\n", e.what());
    return 3;
  }
  const auto end = Clock::now() + std::chrono::duration<double>(args.seconds);
  TargetState msg{};
  msg.header.source_id = args.tag;
  int matched = 0;
  uint64_t n = 0;
  while (Clock::now() < end) {
    msg.header.seq = n++;
    msg.step = static_cast<uint32_t>(n);
    pub->Publish(msg);
    matched = std::max(matched, pub->MatchedSubscribers());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::printf("published %llu\nmatched %d\n", static_cast<unsigned long long>(n), matched);
  return 0;
}

int Subscribe(Bus& bus, const Args& args) {
  auto sub = bus.Subscriber<TargetState>(kTopicTargetState);
  const auto end = Clock::now() + std::chrono::duration<double>(args.seconds);
  std::map<uint32_t, int> counts;
  int matched = 0;
  while (Clock::now() < end) {
    if (sub.WaitFor(std::chrono::milliseconds(50))) {
      for (const TargetState& s : sub.Take()) ++counts[s.header.source_id];
    }
    matched = std::max(matched, sub.MatchedPublishers());
  }
  for (const auto& [tag, count] : counts) std::printf("tag %u %d\n", tag, count);
  std::printf("matched %d\n", matched);
  return 0;
}

Args ParseArgs(int argc, char** argv) {
  const std::string role = argc > 1 ? argv[1] : "";
  const int want = role == "pub" ? 8 : 7;
  if ((role != "pub" && role != "sub") || argc != want) {
    throw std::runtime_error(
        "usage: datri_security_peer pub|sub <backend> <domain> <dir|-> <identity> <seconds> "
        "[<tag> (pub)]");
  }
  Args a;
  a.role = role;
  a.options.backend = ParseBackend(argv[2]);
  a.options.domain_id = static_cast<uint32_t>(std::stoul(argv[3]));
  a.options.security.enabled = std::string(argv[4]) != "-";
  if (a.options.security.enabled) a.options.security.dir = argv[4];
  a.options.security.identity = argv[5];
  a.seconds = std::stod(argv[6]);
  if (role == "pub") a.tag = static_cast<uint32_t>(std::stoul(argv[7]));
  return a;
}

int Run(int argc, char** argv) {
  Args args;
  try {
    args = ParseArgs(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  std::unique_ptr<Bus> bus;
  try {
    bus = MakeBus(args.options);
  } catch (const std::exception& e) {
    std::printf("participant refused: %s\n", e.what());
    return 4;
  }
  return args.role == "pub" ? Publish(*bus, args) : Subscribe(*bus, args);
}

}  // namespace
}  // namespace datri::bus

int main(int argc, char** argv) {
  const int rc = datri::bus::Run(argc, argv);
  std::fflush(stdout);
  return rc;
}
