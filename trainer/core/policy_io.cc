#include "trainer/core/policy_io.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace datri::trainer {
namespace {

// Sample count given to the observation statistics of a loaded policy file.
constexpr double kLoadedObservationCount = 1e6;

// The file's observation mean and std as running statistics ([count, mean..., var...]).
std::vector<double> ObservationStatistics(const agents::PolicyFile& f, int O) {
  std::vector<double> ser(static_cast<std::size_t>(1 + 2 * O));
  // The file keeps no sample count. With a count of one, the first rollout of a fine-tuning
  // run (every world at its first step) would replace the statistics the actor was trained
  // with; this weight lets them move over some thirty updates of 256 worlds instead.
  ser[0] = kLoadedObservationCount;
  for (int i = 0; i < O; ++i) {
    const double mu = f.obs_mean.empty() ? 0.0 : f.obs_mean[i];
    const double sd = f.obs_mean.empty() ? 1.0 : f.obs_std[i];
    ser[1 + i] = mu;
    ser[1 + O + i] = std::max(sd * sd - 1e-8, 0.0);
  }
  return ser;
}

}  // namespace

agents::PolicyFile MakePolicyFile(const Learner& ln) {
  const TrainConfig& cfg = ln.cfg;
  agents::PolicyFile f;
  f.architecture = cfg.architecture;
  f.activation = cfg.activation;
  f.obs_dim = ln.O;
  f.action_dim = kActionDim;
  f.hidden_size = ln.H;
  f.encoder_layers = static_cast<int>(ln.actor->encoder.size());
  for (const auto& o : ln.spec.obs_layout) f.obs_layout.push_back({o.name, o.dim});
  if (cfg.normalize_observations) {
    f.obs_mean = ln.obs_rms.MeanFloat();
    f.obs_std = ln.obs_rms.StdFloat();
    f.obs_clip = static_cast<float>(cfg.obs_clip);
  }
  f.config_hash = TrainConfigHash(cfg);
  f.policy_version = ln.updates;
  f.action_base = cfg.scripted_base ? "scripted" : "none";
  for (const auto& [name, p] : NamedActorTensors(*ln.actor.ptr())) {
    agents::PolicyTensor t;
    t.name = name;
    for (auto s : p->sizes()) t.shape.push_back(s);
    t.data = Flatten({*p});
    f.tensors.push_back(std::move(t));
  }
  return f;
}

void LoadActor(Learner& ln, const agents::PolicyFile& f) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error("LoadActor: policy file " + what);
  };
  const TrainConfig& cfg = ln.cfg;
  if (f.architecture != cfg.architecture) fail("architecture differs from the trainer's");
  if (f.activation != cfg.activation) fail("activation differs from the trainer's");
  if (f.obs_dim != ln.O) fail("obs_dim " + std::to_string(f.obs_dim) + " != " + std::to_string(ln.O));
  if (f.hidden_size != ln.H) fail("hidden_size differs from the trainer's");
  if (f.encoder_layers != static_cast<int>(ln.actor->encoder.size()))
    fail("encoder_layers differs from the trainer's");
  if ((f.action_base == "scripted") != cfg.scripted_base)
    fail("action_base \"" + f.action_base + "\" differs from the trainer's (trainer.scripted_base " +
         (cfg.scripted_base ? "true" : "false") + ")");
  torch::NoGradGuard guard;
  for (const auto& [name, dst] : NamedActorTensors(*ln.actor)) {
    const agents::PolicyTensor& src = f.Tensor(name);
    const std::vector<std::int64_t> shape(dst->sizes().begin(), dst->sizes().end());
    if (src.shape != shape) fail("tensor " + name + " has another shape");
    const torch::Tensor v =
        torch::from_blob(const_cast<float*>(src.data.data()), dst->sizes(), torch::kFloat32);
    dst->copy_(v.to(dst->device()));
  }
  if (cfg.normalize_observations) {
    ln.obs_rms.Deserialize(ObservationStatistics(f, ln.O));
  } else if (!f.obs_mean.empty()) {
    fail("has observation normalisation but the trainer's normalize_observations is off");
  }
  ln.BoundLogStd();
  ln.updates = f.policy_version;
}

void ActorForward(Learner& ln, const float* obs, const float* h_in, int rows,
                  float* mean_out, float* h_out) {
  torch::NoGradGuard guard;
  const int O = ln.O, H = ln.H;
  std::vector<float> obs_n(static_cast<std::size_t>(rows) * O);
  ln.NormalizeObservations(obs, obs_n.data(), rows);
  std::vector<float> h(static_cast<std::size_t>(rows) * H, 0.0f);
  if (H > 0) std::copy(h_in, h_in + h.size(), h.begin());
  torch::Tensor h_new;
  const torch::Tensor mean =
      ln.actor->Step(torch::from_blob(obs_n.data(), {rows, O}).to(ln.device),
                     torch::from_blob(h.data(), {rows, H}).to(ln.device), &h_new)
          .to(torch::kCPU)
          .contiguous();
  std::memcpy(mean_out, mean.data_ptr<float>(), sizeof(float) * rows * kActionDim);
  if (H > 0) {
    const torch::Tensor hc = h_new.to(torch::kCPU).contiguous();
    std::memcpy(h_out, hc.data_ptr<float>(), sizeof(float) * rows * H);
  }
}

TrainConfig ConfigForPolicy(TrainConfig c, const agents::PolicyFile& f) {
  if (f.architecture != "gru" && f.architecture != "mlp")
    throw std::runtime_error("policy file: architecture '" + f.architecture + "'");
  if (f.encoder_layers < 1) throw std::runtime_error("policy file: no encoder layers");
  c.architecture = f.architecture;
  c.activation = f.activation;
  const int width = static_cast<int>(f.Tensor("encoder.0.weight").shape.at(0));
  if (f.architecture == "gru") {
    c.encoder_layers = f.encoder_layers;
    c.encoder_width = width;
    c.gru_hidden = f.hidden_size;
  } else {
    c.mlp_layers = f.encoder_layers;
    c.mlp_width = width;
  }
  c.scripted_base = f.action_base == "scripted";
  c.normalize_observations = !f.obs_mean.empty();
  if (c.normalize_observations) c.obs_clip = f.obs_clip > 0.0f ? f.obs_clip : 1e6;
  return c;
}

}  // namespace datri::trainer
