// datri-trainer: online MAPPO over DDS (see trainer_node.h).
#include "trainer/node/trainer_node.h"
#include "trainer/core/torch_runtime.h"
#include "trainer/core/trainer.h"

#include <cstdlib>

#include <spdlog/spdlog.h>

int main(int argc, char** argv) {
  // Before the DDS threads exist, so that every thread, the critic's included, shares one arena.
  datri::trainer::KeepFreedTensorMemory();
  CLI::App app("datri-trainer: online MAPPO from the agents' transitions; publishes PolicyWeights",
               "datri-trainer");
  datri::runtime::NodeArgs args;
  datri::trainer::TrainerNodeOptions o;
  std::string export_init;
  datri::runtime::AddNodeOptions(app, args);
  app.add_option("--init-policy", o.init,
                 "policy file to start from (default: the scenario's system.policy)")
      ->check(CLI::ExistingFile);
  app.add_flag("--from-scratch", o.from_scratch,
               "fresh actor weights (shapes and observation statistics of the init file, if any)");
  app.add_option("--trainer-config", o.config,
                 "TrainConfig YAML (root mapping or its 'trainer' key; default: the scenario's "
                 "system.trainer_config)")
      ->check(CLI::ExistingFile);
  app.add_option("-o,--out", o.output, "folder for checkpoint.pt, latest.policy, progress.jsonl "
                                       "(default: <system.output>/trainer)");
  app.add_option("--batch-episodes", o.batch_episodes, "episodes of sequences per update")
      ->check(CLI::Range(1, 10000));
  app.add_option("--max-lag", o.max_lag, "accepted behaviour-policy lag, versions")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--grace", o.grace_s, "wall seconds to wait for late transitions after an "
                                       "episode end")
      ->check(CLI::PositiveNumber);
  app.add_option("--critic-warmup", o.critic_warmup,
                 "critic-only updates at the start (-1: 2 when starting from a trained policy, "
                 "whose critic the policy file does not carry; else trainer.critic_warmup_updates)")
      ->check(CLI::Range(-1, 1000000));
  app.add_option("--export-init", export_init,
                 "write the initial policy file (for system.policy) and exit");
  return datri::runtime::RunNode(argc, argv, app, args, [&] {
    o.resume = args.resume;
    setenv("OPENBLAS_NUM_THREADS", "1", 0);
    const auto scenario = datri::runtime::LoadScenario(args.scenario, args.overrides);
    datri::trainer::TrainerNode node(scenario, o);
    if (!export_init.empty()) {
      node.ExportInitial(export_init);
      spdlog::info("wrote {}", export_init);
      return 0;
    }
    datri::trainer::RequireTrainableAgents(scenario);  // before DDS discovery starts
    auto bus = datri::runtime::MakeNodeBus(scenario, "trainer");
    return node.Run(*bus);
  });
}
