// datri-estimator: centralized triangulation and run metrics (see estimator_node.h).
#include "estimator/node/estimator_node.h"

int main(int argc, char** argv) {
  CLI::App app("datri-estimator: fuses delayed detections, scores against truth", "datri-estimator");
  datri::deploy::NodeArgs args;
  datri::deploy::AddNodeOptions(app, args);
  return datri::deploy::RunNode(argc, argv, app, args, [&] {
    const auto scenario = datri::deploy::LoadScenario(args.scenario, args.overrides);
    auto bus = datri::deploy::MakeNodeBus(scenario, "estimator");
    datri::estimator::EstimatorNode node(scenario, *bus);
    return node.Run();
  });
}
