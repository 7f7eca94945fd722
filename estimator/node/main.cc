// datri-estimator: centralized triangulation and run metrics (see estimator_node.h).
#include "estimator/node/estimator_node.h"

int main(int argc, char** argv) {
  CLI::App app("datri-estimator: fuses delayed detections, scores against truth", "datri-estimator");
  datri::runtime::NodeArgs args;
  datri::runtime::AddNodeOptions(app, args);
  return datri::runtime::RunNode(argc, argv, app, args, [&] {
    const auto scenario = datri::runtime::LoadScenario(args.scenario, args.overrides);
    auto bus = datri::runtime::MakeNodeBus(scenario, "estimator");
    datri::estimator::EstimatorNode node(scenario, *bus);
    if (args.resume) node.Resume();
    return node.Run();
  });
}
