// Fast DDS <-> Cyclone DDS interoperability on loopback: every topic (and so every type) in both
// directions, within one process (two participants of different vendors) and across processes
// (this test process and datri_conformance_peer).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "tests/conformance/all_topics.h"

extern char** environ;

namespace datri::bus::testing {
namespace {

constexpr uint32_t kDomain = 42;  // unique to this test binary
using std::chrono::milliseconds;
using std::chrono::steady_clock;

std::unique_ptr<Bus> NewBus(const std::string& backend) {
  BusOptions o;
  o.backend = ParseBackend(backend);
  o.domain_id = kDomain;
  return MakeBus(o);
}

struct Direction {
  std::string pub;
  std::string sub;
};

class CrossVendor : public ::testing::TestWithParam<Direction> {};

TEST_P(CrossVendor, EveryTopicInProcess) {
  auto pub_bus = NewBus(GetParam().pub);
  auto sub_bus = NewBus(GetParam().sub);
  AllTopicsSubscriber sub(*sub_bus);
  AllTopicsPublisher pub(*pub_bus);
  const auto deadline = steady_clock::now() + milliseconds(10000);
  bool done = false;
  while (!done && steady_clock::now() < deadline) {
    pub.PublishAll();
    std::this_thread::sleep_for(milliseconds(50));
    done = sub.Poll();
  }
  EXPECT_TRUE(done) << GetParam().pub << " -> " << GetParam().sub
                    << ", missing:" << sub.Missing();
}

pid_t SpawnPeer(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

// Waits for the child up to `timeout`; returns its exit status, or -1 (then it is killed).
int WaitChild(pid_t pid, milliseconds timeout) {
  const auto deadline = steady_clock::now() + timeout;
  int status = 0;
  while (steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

TEST_P(CrossVendor, EveryTopicAcrossProcessesChildSubscribes) {
  // The child (sub vendor) subscribes; this process (pub vendor) publishes until it is done.
  const pid_t pid = SpawnPeer({DATRI_PEER_EXE, "sub", GetParam().sub, std::to_string(kDomain),
                               "10000"});
  ASSERT_GT(pid, 0);
  auto pub_bus = NewBus(GetParam().pub);
  AllTopicsPublisher pub(*pub_bus);
  const auto deadline = steady_clock::now() + milliseconds(12000);
  int status = -1;
  while (steady_clock::now() < deadline) {
    pub.PublishAll();
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) == pid) {
      status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      break;
    }
    std::this_thread::sleep_for(milliseconds(50));
  }
  if (status == -1) status = WaitChild(pid, milliseconds(100));
  EXPECT_EQ(status, 0) << "child " << GetParam().sub << " did not receive every topic from "
                       << GetParam().pub << " (see its stderr)";
}

TEST_P(CrossVendor, EveryTopicAcrossProcessesChildPublishes) {
  auto sub_bus = NewBus(GetParam().sub);
  AllTopicsSubscriber sub(*sub_bus);
  const pid_t pid = SpawnPeer({DATRI_PEER_EXE, "pub", GetParam().pub, std::to_string(kDomain),
                               "12000"});
  ASSERT_GT(pid, 0);
  const auto deadline = steady_clock::now() + milliseconds(10000);
  bool done = false;
  while (!done && steady_clock::now() < deadline) {
    std::this_thread::sleep_for(milliseconds(20));
    done = sub.Poll();
  }
  kill(pid, SIGTERM);
  WaitChild(pid, milliseconds(3000));
  EXPECT_TRUE(done) << GetParam().pub << " (child) -> " << GetParam().sub
                    << ", missing:" << sub.Missing();
}

std::vector<Direction> Directions() {
  return {{"fastdds", "cyclonedds"}, {"cyclonedds", "fastdds"}, {"fastdds", "fastdds"},
          {"cyclonedds", "cyclonedds"}};
}

INSTANTIATE_TEST_SUITE_P(Vendors, CrossVendor, ::testing::ValuesIn(Directions()),
                         [](const auto& info) { return info.param.pub + "_to_" + info.param.sub; });

}  // namespace
}  // namespace datri::bus::testing
