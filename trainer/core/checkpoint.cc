#include "trainer/core/checkpoint.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "agents/core/base/byte_order.h"
#include "agents/core/base/crc32.h"
#include "agents/core/base/rng.h"

namespace datri::trainer {
namespace {

constexpr int kCheckpointFormat = 1;

// The file: an 8-byte magic, a uint32 container version, the uint32 CRC-32 of the rest (all
// little-endian), then torch's archive (a zip). A bare zip (before the container) still loads;
// torch itself checks no checksum, so a flipped byte resumed as if the file were intact.
constexpr char kSealMagic[8] = {'D', 'A', 'T', 'R', 'I', 'C', 'K', 'P'};
constexpr std::uint32_t kSealVersion = 1;
constexpr std::size_t kSealHeader = 16;

std::string Seal(const std::string& archive) {
  std::string out(kSealMagic, sizeof kSealMagic);
  AppendU32Le(out, kSealVersion);
  AppendU32Le(out, Crc32(archive));
  return out + archive;
}

// The torch archive inside the file at path, after checking its checksum.
std::string UnsealedArchive(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("checkpoint " + path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string bytes = std::move(ss).str();
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error("checkpoint " + path + ": " + what);
  };
  if (bytes.size() >= 4 && bytes.compare(0, 4, "PK\x03\x04") == 0) return bytes;  // no container
  if (bytes.size() < kSealHeader || bytes.compare(0, 8, kSealMagic, 8) != 0)
    fail("not a datri checkpoint (no DATRICKP magic, and not a torch archive)");
  if (ReadU32Le(bytes.data() + 8) != kSealVersion)
    fail("unsupported container version " + std::to_string(ReadU32Le(bytes.data() + 8)));
  const std::uint32_t stored = ReadU32Le(bytes.data() + 12);
  const std::uint32_t computed = Crc32(std::string_view(bytes).substr(kSealHeader));
  if (stored != computed)
    fail("checksum mismatch (stored " + Hex32(stored) + ", computed " + Hex32(computed) +
         "): the file is corrupted or truncated");
  return bytes.substr(kSealHeader);
}

torch::Tensor DoublesTensor(const std::vector<double>& v) {
  return torch::tensor(v, torch::kFloat64);
}

std::vector<double> TensorDoubles(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous().to(torch::kFloat64);
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

template <typename T>
torch::Tensor VecTensor(const std::vector<T>& v, torch::Dtype dtype) {
  torch::Tensor t = torch::empty({static_cast<int64_t>(v.size())}, dtype);
  if (!v.empty()) std::memcpy(t.data_ptr(), v.data(), v.size() * sizeof(T));
  return t;
}

template <typename T>
void TensorToVec(const torch::Tensor& t, std::vector<T>& v, const char* what) {
  const torch::Tensor c = t.contiguous();
  if (static_cast<std::size_t>(c.numel()) * c.element_size() != v.size() * sizeof(T))
    throw std::runtime_error(std::string("checkpoint: '") + what + "' has the wrong size");
  if (!v.empty()) std::memcpy(v.data(), c.data_ptr(), v.size() * sizeof(T));
}

TrainConfig ArchiveConfig(torch::serialize::InputArchive& ar) {
  c10::IValue yaml;
  ar.read("config_yaml", yaml);
  return LoadTrainConfig(YAML::Load(yaml.toStringRef()));
}

// Counters [format, global_step, updates, N, C, O, S]; throws when the format or the env spec
// differs from this learner's.
std::vector<double> CheckedCounters(torch::serialize::InputArchive& ar, const Learner& ln,
                                    const std::string& path) {
  torch::Tensor counters;
  ar.read("counters", counters);
  const auto cnt = TensorDoubles(counters);
  if (cnt.size() != 7 || static_cast<int>(cnt[0]) != kCheckpointFormat)
    throw std::runtime_error("checkpoint " + path + ": unsupported checkpoint format");
  if (static_cast<int>(cnt[3]) != ln.spec.num_envs ||
      static_cast<int>(cnt[4]) != ln.spec.num_agents || static_cast<int>(cnt[5]) != ln.O ||
      static_cast<int>(cnt[6]) != ln.S)
    throw std::runtime_error("checkpoint " + path + ": env spec differs (saved N=" +
                             std::to_string(static_cast<int>(cnt[3])) + " C=" +
                             std::to_string(static_cast<int>(cnt[4])) + " obs_dim=" +
                             std::to_string(static_cast<int>(cnt[5])) + " state_dim=" +
                             std::to_string(static_cast<int>(cnt[6])) + ")");
  return cnt;
}

void CheckSameShapes(const TrainConfig& saved, const TrainConfig& cfg, const std::string& path) {
  auto same = [&](const char* field, auto a, auto b) {
    if (a != b)
      throw std::runtime_error("checkpoint " + path + ": network shape field '" + field +
                               "' differs from this trainer's config");
  };
  same("architecture", saved.architecture, cfg.architecture);
  same("activation", saved.activation, cfg.activation);
  same("encoder_width", saved.encoder_width, cfg.encoder_width);
  same("encoder_layers", saved.encoder_layers, cfg.encoder_layers);
  same("gru_hidden", saved.gru_hidden, cfg.gru_hidden);
  same("mlp_width", saved.mlp_width, cfg.mlp_width);
  same("mlp_layers", saved.mlp_layers, cfg.mlp_layers);
  same("critic_width", saved.critic_width, cfg.critic_width);
  same("critic_layers", saved.critic_layers, cfg.critic_layers);
}

}  // namespace

void SaveCheckpoint(const Learner& ln, const RolloutCollector* rollout, const std::string& path) {
  torch::serialize::OutputArchive ar;
  torch::serialize::OutputArchive a_ar, c_ar, ao_ar, co_ar;
  ln.actor->save(a_ar);
  ln.critic->save(c_ar);
  ln.actor_opt->save(ao_ar);
  ln.critic_opt->save(co_ar);
  ar.write("actor", a_ar);
  ar.write("critic", c_ar);
  ar.write("actor_optimizer", ao_ar);
  ar.write("critic_optimizer", co_ar);
  ar.write("config_yaml", c10::IValue(TrainConfigToYaml(ln.cfg)));
  ar.write("counters",
           torch::tensor(std::vector<int64_t>{kCheckpointFormat, ln.global_step, ln.updates,
                                              ln.spec.num_envs, ln.spec.num_agents, ln.O, ln.S},
                         torch::kInt64));
  ar.write("obs_rms", DoublesTensor(ln.obs_rms.Serialize()));
  ar.write("state_rms", DoublesTensor(ln.state_rms.Serialize()));
  ar.write("ret_rms", DoublesTensor(ln.ret_rms.Serialize()));
  ar.write("generator", ln.gen.get_state());
  const std::vector<float> none;
  ar.write("cur_obs", VecTensor(rollout ? rollout->cur_obs : none, torch::kFloat32));
  ar.write("cur_state", VecTensor(rollout ? rollout->cur_state : none, torch::kFloat32));
  ar.write("cur_h", VecTensor(rollout ? rollout->cur_h : none, torch::kFloat32));
  ar.write("cur_start", VecTensor(rollout ? rollout->cur_start : none, torch::kFloat32));
  std::string env_bytes;
  const bool has_env = rollout && rollout->env().SaveState(&env_bytes);
  const std::vector<std::uint8_t> eb(env_bytes.begin(), env_bytes.end());
  ar.write("env_state_valid", torch::tensor(std::vector<int64_t>{has_env ? 1 : 0}, torch::kInt64));
  ar.write("env_state", VecTensor(eb, torch::kUInt8));
  std::ostringstream archive;
  ar.save_to(archive);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << Seal(std::move(archive).str());
    out.close();
    if (!out) throw std::runtime_error("checkpoint: cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("checkpoint: cannot rename " + tmp + " to " + path);
}

bool LoadCheckpoint(Learner& ln, RolloutCollector* rollout, const std::string& path) {
  torch::serialize::InputArchive ar;
  std::istringstream archive(UnsealedArchive(path));
  ar.load_from(archive);
  const std::vector<double> cnt = CheckedCounters(ar, ln, path);
  CheckSameShapes(ArchiveConfig(ar), ln.cfg, path);
  torch::serialize::InputArchive a_ar, c_ar, ao_ar, co_ar;
  ar.read("actor", a_ar);
  ar.read("critic", c_ar);
  ar.read("actor_optimizer", ao_ar);
  ar.read("critic_optimizer", co_ar);
  ln.actor->load(a_ar);
  ln.critic->load(c_ar);
  ln.actor->to(ln.device);
  ln.critic->to(ln.device);
  ln.actor_opt->load(ao_ar);
  ln.critic_opt->load(co_ar);
  ln.BoundLogStd();  // a resumed run may bound the noise more tightly than the saved one did
  ln.global_step = static_cast<std::int64_t>(cnt[1]);
  ln.updates = static_cast<std::int64_t>(cnt[2]);
  // InputArchive::read set_()s into a defined tensor: read each key into a fresh one.
  auto read = [&](const char* key) {
    torch::Tensor t;
    ar.read(key, t);
    return t;
  };
  ln.obs_rms.Deserialize(TensorDoubles(read("obs_rms")));
  ln.state_rms.Deserialize(TensorDoubles(read("state_rms")));
  ln.ret_rms.Deserialize(TensorDoubles(read("ret_rms")));
  ln.gen.set_state(read("generator"));
  const torch::Tensor valid = read("env_state_valid");
  const torch::Tensor env_state = read("env_state");
  bool restored = false;
  if (rollout && valid.item<int64_t>() == 1) {
    std::vector<std::uint8_t> eb(static_cast<std::size_t>(env_state.numel()));
    TensorToVec(env_state, eb, "env_state");
    restored = rollout->env().LoadState(
        std::string_view(reinterpret_cast<const char*>(eb.data()), eb.size()));
  }
  if (restored) {
    TensorToVec(read("cur_obs"), rollout->cur_obs, "cur_obs");
    TensorToVec(read("cur_state"), rollout->cur_state, "cur_state");
    TensorToVec(read("cur_h"), rollout->cur_h, "cur_h");
    TensorToVec(read("cur_start"), rollout->cur_start, "cur_start");
  } else if (rollout) {
    rollout->Reset(Rng::Derive(ln.cfg.seed, static_cast<std::uint64_t>(ln.updates))());
  }
  return restored;
}

}  // namespace datri::trainer
