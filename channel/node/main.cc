// datri-channel: per-link delay, loss and noise emulation (see channel_node.h).
#include "channel/node/channel_node.h"

int main(int argc, char** argv) {
  CLI::App app("datri-channel: emulated network between agents and the estimator", "datri-channel");
  datri::runtime::NodeArgs args;
  datri::runtime::AddNodeOptions(app, args);
  return datri::runtime::RunNode(argc, argv, app, args, [&] {
    const auto scenario = datri::runtime::LoadScenario(args.scenario, args.overrides);
    auto bus = datri::runtime::MakeNodeBus(scenario, "channel");
    datri::channel::ChannelNode node(scenario, *bus);
    if (args.resume) node.Resume();
    return node.Run();
  });
}
