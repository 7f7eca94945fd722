#include "trainer/tools/train_run.h"

#include <ostream>

#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_config.h"
#include "agents/core/base/yaml_override.h"
#include "agents/core/observation.h"

namespace datri::trainer {

void Validate(const RunConfig& c, std::string_view path) { ValidateFields(c, path); }

TrainFile LoadTrainFile(const YAML::Node& root) {
  if (root && !root.IsNull() && !root.IsMap())
    throw ConfigError("(root)", "expected a mapping with env, trainer, run");
  return LoadConfig<TrainFile>(root, "");
}

TrainFile LoadTrainFileFromPath(const std::string& file) { return LoadTrainFile(ReadYamlFile(file)); }

std::string TrainFileToYaml(const TrainFile& t) { return ToYamlText(t); }

void WriteCurveHeader(std::ostream& os) {
  os << "update,global_step,env_steps,wall_s,mean_reward,episodes,episode_return,"
        "valid_tri_rate,episode_length,policy_loss,value_loss,entropy,approx_kl,clip_fraction,"
        "expert_loss,actor_lr,fps,env_step_s,rollout_s,update_s";
  for (int d = 0; d < world::kNumCurriculumDims; ++d)
    os << ",level_" << ToString(static_cast<world::CurriculumDim>(d));
  os << "\n";
}

void WriteCurveRow(std::ostream& os, const CurveRow& r) {
  os << r.update << "," << r.global_step << "," << r.env_steps << "," << r.wall_s << ","
     << r.mean_reward << "," << r.episodes << ",";
  // An update in which no episode ended has no episode statistics: empty fields, so that a
  // reader cannot take them for a return, a validity and a length of 0.
  if (r.episodes > 0) os << r.episode_return << "," << r.valid_rate << "," << r.episode_length;
  else os << ",,";
  os << "," << r.policy_loss << "," << r.value_loss << ","
     << r.entropy << "," << r.approx_kl << "," << r.clip_fraction << "," << r.expert_loss << "," << r.actor_lr << ","
     << r.fps << "," << r.env_step_s << "," << r.rollout_s << "," << r.update_s;
  for (int d = 0; d < world::kNumCurriculumDims; ++d) os << "," << r.levels[d];
  os << "\n";
}

}  // namespace datri::trainer
