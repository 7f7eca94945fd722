// datri-channel: per-link delay, loss and noise emulation (see channel_node.h).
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("datri-channel: emulated network between agents and the estimator", "datri-channel");
  datri::runtime::NodeArgs args;
  datri::runtime::AddNodeOptions(app, args);
  return datri::runtime::RunNode(argc, argv, app, args, [&] {
    const auto scenario = datri::runtime::LoadScenario(args.scenario, args.overrides);
    SetNice(scenario.system.channel_nice);
    auto bus = datri::runtime::MakeNodeBus(scenario, "channel");
    datri::channel::ChannelNode node(scenario, *bus);
    if (args.resume) node.Resume();
    return node.Run();
  });
}
