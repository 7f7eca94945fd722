// Policy file reading and Eigen inference against an independent double-precision reference.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <cstdio>
#include <string>
#include <vector>

#include "agents/core/base/crc32.h"
#include "agents/core/base/rng.h"
#include "agents/core/policy.h"
#include "agents/core/policy_file.h"

namespace datri::agents {
namespace {

PolicyTensor Random(Rng& rng, const std::string& name, std::vector<std::int64_t> shape) {
  PolicyTensor t{name, shape, {}};
  std::int64_t n = 1;
  for (auto s : shape) n *= s;
  for (std::int64_t i = 0; i < n; ++i) t.data.push_back(static_cast<float>(rng.Uniform(-0.8, 0.8)));
  return t;
}

// obs 3 -> encoder 4 -> GRU 2 -> 7, with observation normalisation.
PolicyFile SmallGru(std::uint64_t seed) {
  Rng rng(seed);
  PolicyFile f;
  f.architecture = "gru";
  f.obs_dim = 3;
  f.hidden_size = 2;
  f.encoder_layers = 1;
  f.obs_layout = {{"a", 1}, {"b", 2}};
  f.obs_mean = {0.5f, -1.0f, 2.0f};
  f.obs_std = {2.0f, 0.5f, 1.5f};
  f.obs_clip = 3.0f;
  f.config_hash = "0123456789abcdef";
  f.policy_version = 42;
  f.tensors = {Random(rng, "encoder.0.weight", {4, 3}), Random(rng, "encoder.0.bias", {4}),
               Random(rng, "gru.weight_ih", {6, 4}),    Random(rng, "gru.weight_hh", {6, 2}),
               Random(rng, "gru.bias_ih", {6}),         Random(rng, "gru.bias_hh", {6}),
               Random(rng, "head.weight", {7, 2}),      Random(rng, "head.bias", {7}),
               Random(rng, "log_std", {7})};
  return f;
}

// Straightforward scalar GRU in double, written from the torch documentation formulas.
void Reference(const PolicyFile& f, const float* obs, const float* h, double* mean, double* h_out) {
  auto T = [&](const char* n) { return f.Tensor(n).data; };
  std::vector<double> x(3), e(4);
  for (int i = 0; i < 3; ++i)
    x[i] = std::clamp((obs[i] - f.obs_mean[i]) / static_cast<double>(f.obs_std[i]), -3.0, 3.0);
  const auto w = T("encoder.0.weight"), b = T("encoder.0.bias");
  for (int o = 0; o < 4; ++o) {
    double s = b[o];
    for (int i = 0; i < 3; ++i) s += w[o * 3 + i] * x[i];
    e[o] = std::tanh(s);
  }
  const auto wi = T("gru.weight_ih"), wh = T("gru.weight_hh"), bi = T("gru.bias_ih"),
             bh = T("gru.bias_hh");
  auto gi = [&](int row) {
    double s = bi[row];
    for (int i = 0; i < 4; ++i) s += wi[row * 4 + i] * e[i];
    return s;
  };
  auto gh = [&](int row) {
    double s = bh[row];
    for (int i = 0; i < 2; ++i) s += wh[row * 2 + i] * h[i];
    return s;
  };
  auto sig = [](double v) { return 1.0 / (1.0 + std::exp(-v)); };
  for (int j = 0; j < 2; ++j) {
    const double r = sig(gi(j) + gh(j)), z = sig(gi(2 + j) + gh(2 + j));
    const double n = std::tanh(gi(4 + j) + r * gh(4 + j));
    h_out[j] = (1 - z) * n + z * h[j];
  }
  const auto hw = T("head.weight"), hb = T("head.bias");
  for (int a = 0; a < 7; ++a) mean[a] = hb[a] + hw[a * 2] * h_out[0] + hw[a * 2 + 1] * h_out[1];
}

TEST(PolicyFile, RoundTripAndGruForwardMatchesScalarReference) {
  const PolicyFile f = SmallGru(3);
  const PolicyFile back = ParsePolicyFile(SerializePolicyFile(f));
  EXPECT_EQ(back.policy_version, 42);
  EXPECT_EQ(back.config_hash, f.config_hash);
  ASSERT_EQ(back.obs_layout.size(), 2u);
  EXPECT_EQ(back.obs_layout[1].name, "b");
  EXPECT_EQ(back.Tensor("gru.weight_hh").data, f.Tensor("gru.weight_hh").data);
  auto p = Policy::FromFile(back, "mem");
  ASSERT_EQ(p->hidden_size(), 2);
  Rng rng(9);
  for (int k = 0; k < 50; ++k) {
    float obs[3], h[2], mean[7], h2[2];
    double rm[7], rh[2];
    for (float& o : obs) o = static_cast<float>(rng.Uniform(-8, 8));  // some get clipped
    for (float& v : h) v = static_cast<float>(rng.Uniform(-1, 1));
    Reference(f, obs, h, rm, rh);
    p->Forward(obs, h, mean, h2);
    for (int a = 0; a < 7; ++a) EXPECT_NEAR(mean[a], rm[a], 1e-5);
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(h2[j], rh[j], 1e-5);
    float act[7], h3[2];
    p->Act(obs, h, act, h3);
    for (int a = 0; a < 7; ++a) EXPECT_EQ(act[a], std::clamp(mean[a], -1.0f, 1.0f));
  }
}

// A residual policy's mean is the scripted base plus the network's output, for acting and for
// sampling (whose log-probability is then the clipped Gaussian's around that sum); without a base
// it refuses to act. The paper's actor keeps the header it always had.
TEST(PolicyFile, ResidualPolicyAddsItsBaseAndRefusesToActWithoutIt) {
  PolicyFile f = SmallGru(5);
  EXPECT_EQ(SerializePolicyFile(f).find("action_base"), std::string::npos);
  f.action_base = "scripted";
  const PolicyFile back = ParsePolicyFile(SerializePolicyFile(f));
  EXPECT_EQ(back.action_base, "scripted");
  auto p = Policy::FromFile(back, "mem");
  ASSERT_TRUE(p->scripted_base());
  EXPECT_FALSE(Policy::FromFile(SmallGru(5), "mem")->scripted_base());
  Rng rng(11);
  for (int k = 0; k < 30; ++k) {
    float obs[3], h[2], base[7], act[7], h2[2];
    double rm[7], rh[2];
    for (float& o : obs) o = static_cast<float>(rng.Uniform(-4, 4));
    for (float& v : h) v = static_cast<float>(rng.Uniform(-1, 1));
    for (float& b : base) b = static_cast<float>(rng.Uniform(-1, 1));
    Reference(f, obs, h, rm, rh);
    p->Act(obs, h, act, h2, base);
    for (int a = 0; a < 7; ++a)
      EXPECT_NEAR(act[a], std::clamp(rm[a] + base[a], -1.0, 1.0), 1e-5);
    Rng a_rng(k), b_rng(k);
    float sampled[7];
    const float lp = p->Sample(obs, h, a_rng, sampled, h2, base);
    float noise[7], mean[7];
    for (int a = 0; a < 7; ++a) {
      noise[a] = static_cast<float>(b_rng.Normal());
      mean[a] = static_cast<float>(rm[a] + base[a]);
    }
    float expect[7];
    const double expect_lp = SampleClippedGaussian(mean, p->log_std().data(), noise, 7, expect);
    for (int a = 0; a < 7; ++a) EXPECT_NEAR(sampled[a], expect[a], 1e-5);
    EXPECT_NEAR(lp, expect_lp, 1e-3);
  }
  float obs[3] = {0, 0, 0}, h[2] = {0, 0}, act[7], h2[2];
  EXPECT_THROW(p->Act(obs, h, act, h2), std::invalid_argument);
  f.action_base = "pid";
  EXPECT_THROW(ParsePolicyFile(SerializePolicyFile(f), "x.pol"), std::runtime_error);
}

// `body` with the format-2 trailer: its CRC-32, little-endian.
std::string Seal(std::string body) {
  const std::uint32_t crc = Crc32(body);
  for (int i = 0; i < 4; ++i) body.push_back(static_cast<char>((crc >> (8 * i)) & 0xFF));
  return body;
}

// Files written before the one extension (.datri from datri-train, .dpol from datri-trainer)
// keep loading: the reader goes by the content, never by the name.
TEST(PolicyFile, ReadsTheSameContentWhateverTheExtension) {
  const PolicyFile f = SmallGru(5);
  const std::string bytes = SerializePolicyFile(f);
  const std::string dir = ::testing::TempDir();
  for (const char* name : {"p.policy", "p.datri", "p.dpol", "p_no_extension"}) {
    const std::string path = dir + "/" + name;
    {
      std::FILE* out = std::fopen(path.c_str(), "wb");
      ASSERT_NE(out, nullptr) << path;
      ASSERT_EQ(std::fwrite(bytes.data(), 1, bytes.size(), out), bytes.size());
      std::fclose(out);
    }
    const PolicyFile back = ReadPolicyFile(path);
    EXPECT_EQ(back.policy_version, f.policy_version) << name;
    EXPECT_EQ(back.config_hash, f.config_hash) << name;
    EXPECT_EQ(back.Tensor("head.weight").data, f.Tensor("head.weight").data) << name;
    std::remove(path.c_str());
  }
}

std::string LoadError(const std::string& bytes) {
  try {
    Policy::FromFile(ParsePolicyFile(bytes, "test.pol"), "test.pol");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(PolicyFile, ErrorsNameWhatIsWrong) {
  auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos;
  };
  const std::string good = SerializePolicyFile(SmallGru(1));
  EXPECT_EQ(LoadError(good), "");
  std::string bad = good;
  bad[0] = 'X';
  EXPECT_TRUE(has(LoadError(bad), "bad magic")) << LoadError(bad);
  bad = good;
  bad[8] = 3;  // format version 3
  EXPECT_TRUE(has(LoadError(bad), "unsupported format version 3")) << LoadError(bad);
  EXPECT_TRUE(has(LoadError(bad), "policy file test.pol:")) << LoadError(bad);
  // The structure behind an intact checksum: each file below is resealed with a valid trailer.
  const std::string body = good.substr(0, good.size() - 4);
  EXPECT_TRUE(has(LoadError(Seal(body.substr(0, body.size() - 5))), "truncated"));
  EXPECT_TRUE(has(LoadError(Seal(body.substr(0, 40))), "truncated"));
  EXPECT_TRUE(has(LoadError(good.substr(0, 10)), "truncated"));
  EXPECT_TRUE(has(LoadError(Seal(body + "xyz")), "trailing"));
  PolicyFile f = SmallGru(1);
  for (auto& t : f.tensors)
    if (t.name == "gru.weight_ih") {
      t.shape = {6, 5};
      t.data.resize(30, 0.0f);
    }
  const std::string shape_err = LoadError(SerializePolicyFile(f));
  EXPECT_TRUE(has(shape_err, "'gru.weight_ih' has shape [6, 5], expected [6, 4]")) << shape_err;

  f = SmallGru(1);
  f.tensors.pop_back();
  EXPECT_TRUE(has(LoadError(SerializePolicyFile(f)), "log_std"));
  f = SmallGru(1);
  f.architecture = "lstm";
  EXPECT_TRUE(has(LoadError(SerializePolicyFile(f)), "unknown architecture 'lstm'"));
  f = SmallGru(1);
  f.obs_dim = 4;
  f.obs_mean.push_back(0.0f);
  f.obs_std.push_back(1.0f);
  EXPECT_TRUE(has(LoadError(SerializePolicyFile(f)), "obs_layout dims sum to 3, obs_dim is 4"));
  EXPECT_THROW(Policy::Load("/nonexistent/x.pol"), std::runtime_error);
}

// The CRC-32 of the standard check string, as every CRC-32/IEEE implementation gives it, and
// the same in two pieces.
TEST(Crc32, MatchesTheStandardCheckValue) {
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(Crc32("6789", Crc32("12345")), 0xCBF43926u);
  EXPECT_EQ(Crc32(""), 0u);
}

TEST(PolicyFile, AFlippedBitAnywhereIsACorruptedFile) {
  const std::string good = SerializePolicyFile(SmallGru(1));
  ASSERT_EQ(good.substr(8, 4), std::string("\x02\0\0\0", 4));  // written as format 2
  // Every byte of the header and data (the magic and version fail before the checksum).
  for (std::size_t i = 12; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ (1 << (i % 8)));
    const std::string err = LoadError(bad);
    ASSERT_NE(err.find("checksum mismatch"), std::string::npos) << "byte " << i << ": " << err;
  }
  EXPECT_NE(LoadError(good.substr(0, good.size() - 1)).find("checksum mismatch"),
            std::string::npos);
}

TEST(PolicyFile, FormatOneWithoutChecksumStillLoads) {
  const std::string good = SerializePolicyFile(SmallGru(1));
  std::string v1 = good.substr(0, good.size() - 4);
  v1[8] = 1;
  EXPECT_EQ(LoadError(v1), "");
  const PolicyFile a = ParsePolicyFile(v1), b = ParsePolicyFile(good);
  ASSERT_EQ(a.tensors.size(), b.tensors.size());
  for (std::size_t k = 0; k < a.tensors.size(); ++k) EXPECT_EQ(a.tensors[k].data, b.tensors[k].data);
}

TEST(PolicyFile, NonFiniteValuesAreRefusedByName) {
  PolicyFile f = SmallGru(1);
  f.tensors[1].data[0] = std::numeric_limits<float>::quiet_NaN();
  const std::string nan_err = LoadError(SerializePolicyFile(f));
  EXPECT_NE(nan_err.find("tensor '" + f.tensors[1].name + "' has a non-finite value at index 0"),
            std::string::npos)
      << nan_err;
  f = SmallGru(1);
  f.tensors.back().data[2] = std::numeric_limits<float>::infinity();
  EXPECT_NE(LoadError(SerializePolicyFile(f)).find("non-finite value at index 2"),
            std::string::npos);
  f = SmallGru(1);
  ASSERT_FALSE(f.obs_mean.empty());
  f.obs_mean[0] = std::numeric_limits<float>::quiet_NaN();
  // JSON has no NaN: the writer puts null there, which the reader refuses by the field's name.
  const std::string mean_err = LoadError(SerializePolicyFile(f));
  EXPECT_NE(mean_err.find("'mean'"), std::string::npos) << mean_err;
}

// An MLP policy (no hidden state) with identity normalisation against a scalar reference.
TEST(PolicyFile, MlpForwardMatchesScalarReference) {
  Rng rng(4);
  PolicyFile f;
  f.architecture = "mlp";
  f.activation = "relu";
  f.obs_dim = 3;
  f.hidden_size = 0;
  f.encoder_layers = 2;
  f.tensors = {Random(rng, "encoder.0.weight", {5, 3}), Random(rng, "encoder.0.bias", {5}),
               Random(rng, "encoder.1.weight", {4, 5}), Random(rng, "encoder.1.bias", {4}),
               Random(rng, "head.weight", {7, 4}),      Random(rng, "head.bias", {7}),
               Random(rng, "log_std", {7})};
  f.tensors.back().data.assign(7, -3.0f);  // std 0.0498
  auto p = Policy::FromFile(ParsePolicyFile(SerializePolicyFile(f)), "mem");
  EXPECT_EQ(p->hidden_size(), 0);
  for (int k = 0; k < 20; ++k) {
    std::vector<double> x(3);
    float obs[3], mean[7];
    for (int i = 0; i < 3; ++i) x[i] = obs[i] = static_cast<float>(rng.Uniform(-2, 2));
    for (int l = 0; l < 3; ++l) {
      const std::string n = l < 2 ? "encoder." + std::to_string(l) : "head";
      const auto& w = f.Tensor(n + ".weight");
      const auto& b = f.Tensor(n + ".bias");
      std::vector<double> y(static_cast<std::size_t>(w.shape[0]));
      for (int o = 0; o < w.shape[0]; ++o) {
        double s = b.data[o];
        for (int i = 0; i < w.shape[1]; ++i) s += w.data[o * w.shape[1] + i] * x[i];
        y[o] = l < 2 ? std::max(0.0, s) : s;
      }
      x = y;
    }
    p->Forward(obs, nullptr, mean, nullptr);
    for (int a = 0; a < 7; ++a) EXPECT_NEAR(mean[a], x[a], 1e-5);
  }
  // Sampling: clip(mean + exp(log_std) N(0,1)); Monte Carlo mean and std per component.
  float obs[3] = {0.1f, 0.2f, 0.3f}, mean[7], act[7];
  p->Forward(obs, nullptr, mean, nullptr);
  Rng srng(5);
  std::vector<double> sum(7, 0.0), sq(7, 0.0);
  const int kDraws = 4000;
  for (int k = 0; k < kDraws; ++k) {
    p->Sample(obs, nullptr, srng, act, nullptr);
    for (int a = 0; a < 7; ++a) {
      EXPECT_LE(std::abs(act[a]), 1.0f);
      sum[a] += act[a];
      sq[a] += act[a] * act[a];
    }
  }
  for (int a = 0; a < 7; ++a) {
    if (std::abs(mean[a]) > 0.8f) continue;  // clipping would bias the moments
    const double m = sum[a] / kDraws, sd = std::sqrt(sq[a] / kDraws - m * m);
    EXPECT_NEAR(m, mean[a], 4 * 0.0498 / std::sqrt(kDraws) + 1e-4);
    EXPECT_NEAR(sd, std::exp(-3.0), 0.004);
  }
}

}  // namespace
}  // namespace datri::agents
