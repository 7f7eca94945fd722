// datri-target: episode master and ground-truth target motion (see target_node.h).
#include "target/node/target_node.h"

int main(int argc, char** argv) {
  CLI::App app("datri-target: episode master; publishes Episode and TargetState truth",
               "datri-target");
  datri::runtime::NodeArgs args;
  datri::runtime::AddNodeOptions(app, args);
  return datri::runtime::RunNode(argc, argv, app, args, [&] {
    const auto scenario = datri::runtime::LoadScenario(args.scenario, args.overrides);
    auto bus = datri::runtime::MakeNodeBus(scenario, "target");
    datri::target::TargetNode node(scenario, *bus);
    if (args.resume) node.Resume();
    return node.Run();
  });
}
