// datri-channel: per-link delay, loss and noise emulation (see channel_node.h).
#include <sched.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>

#include <spdlog/spdlog.h>

#include "channel/node/channel_node.h"

namespace {

// Before the bus exists, so that the vendor's receive threads inherit it.
void SetNice(int nice) {
  if (nice == 0) return;
  if (setpriority(PRIO_PROCESS, 0, nice) != 0)
    spdlog::info("channel: system.channel_nice {} not applied ({}); default priority", nice,
                 std::strerror(errno));
}

// SCHED_FIFO for the calling thread, before the bus exists: the vendor's receive threads and
// the release loop inherit it. False (and logged) when refused.
bool SetRealtime(int priority) {
  if (priority == 0) return false;
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
    spdlog::info("channel: system.channel_realtime_priority {} not applied ({}); "
                 "system.channel_nice instead", priority, std::strerror(errno));
    return false;
  }
  spdlog::info("channel: SCHED_FIFO priority {}", priority);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("datri-channel: emulated network between agents and the estimator", "datri-channel");
  datri::runtime::NodeArgs args;
  datri::runtime::AddNodeOptions(app, args);
  return datri::runtime::RunNode(argc, argv, app, args, [&] {
    const auto scenario = datri::runtime::LoadScenario(args.scenario, args.overrides);
    if (!SetRealtime(scenario.system.channel_realtime_priority))
      SetNice(scenario.system.channel_nice);
    auto bus = datri::runtime::MakeNodeBus(scenario, "channel");
    datri::channel::ChannelNode node(scenario, *bus);
    if (args.resume) node.Resume();
    return node.Run();
  });
}
