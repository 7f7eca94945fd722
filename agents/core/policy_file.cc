#include "agents/core/policy_file.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "agents/core/base/byte_order.h"
#include "agents/core/base/crc32.h"

namespace datri::agents {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(std::string_view source, const std::string& what) {
  throw std::runtime_error("policy file " + std::string(source) + ": " + what);
}

// The bytes before the CRC-32 trailer, after checking it.
std::string_view CheckedBody(std::string_view bytes, std::string_view source) {
  if (bytes.size() < 20)
    Fail(source, "truncated: " + std::to_string(bytes.size()) +
                     " bytes, shorter than the preamble and the checksum");
  const std::string_view body = bytes.substr(0, bytes.size() - 4);
  const std::uint32_t stored = ReadU32Le(bytes.data() + body.size());
  const std::uint32_t computed = Crc32(body);
  if (stored != computed)
    Fail(source, "checksum mismatch (stored " + Hex32(stored) + ", computed " + Hex32(computed) +
                     "): the file is corrupted or truncated");
  return body;
}

void CheckFinite(const std::vector<float>& values, std::string_view what,
                 std::string_view source) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      Fail(source, std::string(what) + " has a non-finite value at index " + std::to_string(i));
}

template <typename T>
T Get(const json& j, const char* key, std::string_view source) {
  if (!j.contains(key)) Fail(source, std::string("header lacks field '") + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception& e) {
    Fail(source, std::string("header field '") + key + "' has the wrong type (" + e.what() + ")");
  }
}

}  // namespace

const PolicyTensor& PolicyFile::Tensor(std::string_view name) const {
  for (const auto& t : tensors)
    if (t.name == name) return t;
  throw std::runtime_error("policy file: missing tensor '" + std::string(name) + "'");
}

PolicyFile ParsePolicyFile(std::string_view bytes, std::string_view source) {
  if (bytes.size() < 16) Fail(source, "truncated: " + std::to_string(bytes.size()) +
                                          " bytes, shorter than the 16-byte preamble");
  if (std::memcmp(bytes.data(), kPolicyMagic, 8) != 0)
    Fail(source, "bad magic (not a datri policy file; expected \"DATRIPOL\")");
  const std::uint32_t version = ReadU32Le(bytes.data() + 8);
  if (version != kPolicyFormatVersion && version != kPolicyFormatWithoutChecksum)
    Fail(source, "unsupported format version " + std::to_string(version) + " (this reader reads " +
                     std::to_string(kPolicyFormatWithoutChecksum) + " and " +
                     std::to_string(kPolicyFormatVersion) + ")");
  if (version == kPolicyFormatVersion) bytes = CheckedBody(bytes, source);
  const std::uint32_t header_len = ReadU32Le(bytes.data() + 12);
  if (16ull + header_len > bytes.size())
    Fail(source, "truncated: header of " + std::to_string(header_len) + " bytes runs past the end");
  json h;
  try {
    h = json::parse(bytes.substr(16, header_len));
  } catch (const json::exception& e) {
    Fail(source, std::string("header is not valid JSON: ") + e.what());
  }
  PolicyFile f;
  f.architecture = Get<std::string>(h, "architecture", source);
  f.activation = Get<std::string>(h, "activation", source);
  f.obs_dim = Get<int>(h, "obs_dim", source);
  f.action_dim = Get<int>(h, "action_dim", source);
  f.hidden_size = Get<int>(h, "hidden_size", source);
  f.encoder_layers = Get<int>(h, "encoder_layers", source);
  f.config_hash = Get<std::string>(h, "config_hash", source);
  f.policy_version = Get<std::int64_t>(h, "policy_version", source);
  if (h.contains("action_base")) {
    f.action_base = Get<std::string>(h, "action_base", source);
    if (f.action_base != "none" && f.action_base != "scripted")
      Fail(source, "action_base '" + f.action_base + "' is neither \"none\" nor \"scripted\"");
  }
  if (h.contains("obs_layout"))
    for (const auto& e : h.at("obs_layout"))
      f.obs_layout.push_back({Get<std::string>(e, "name", source), Get<int>(e, "dim", source)});
  if (h.contains("obs_normalization") && !h.at("obs_normalization").is_null()) {
    const json& n = h.at("obs_normalization");
    f.obs_mean = Get<std::vector<float>>(n, "mean", source);
    f.obs_std = Get<std::vector<float>>(n, "std", source);
    f.obs_clip = Get<float>(n, "clip", source);
    if (static_cast<int>(f.obs_mean.size()) != f.obs_dim ||
        static_cast<int>(f.obs_std.size()) != f.obs_dim)
      Fail(source, "obs_normalization mean/std have " + std::to_string(f.obs_mean.size()) + "/" +
                       std::to_string(f.obs_std.size()) + " entries, expected obs_dim " +
                       std::to_string(f.obs_dim));
    CheckFinite(f.obs_mean, "obs_normalization mean", source);
    CheckFinite(f.obs_std, "obs_normalization std", source);
    for (float s : f.obs_std)
      if (!(s > 0.0f)) Fail(source, "obs_normalization std has a non-positive entry");
  }
  const std::size_t data_start = 16ull + header_len;
  const std::size_t data_size = bytes.size() - data_start;
  std::size_t data_end = 0;
  for (const auto& e : Get<json>(h, "tensors", source)) {
    PolicyTensor t;
    t.name = Get<std::string>(e, "name", source);
    t.shape = Get<std::vector<std::int64_t>>(e, "shape", source);
    const auto offset = Get<std::uint64_t>(e, "offset", source);
    std::uint64_t count = 1;
    for (auto s : t.shape) {
      if (s < 0) Fail(source, "tensor '" + t.name + "' has a negative dimension");
      count *= static_cast<std::uint64_t>(s);
    }
    const std::uint64_t nbytes = count * sizeof(float);
    if (offset + nbytes > data_size)
      Fail(source, "truncated: tensor '" + t.name + "' needs bytes [" + std::to_string(offset) +
                       ", " + std::to_string(offset + nbytes) + ") of the data section, which has " +
                       std::to_string(data_size));
    t.data.resize(count);
    std::memcpy(t.data.data(), bytes.data() + data_start + offset, nbytes);
    CheckFinite(t.data, "tensor '" + t.name + "'", source);
    data_end = std::max<std::size_t>(data_end, offset + nbytes);
    f.tensors.push_back(std::move(t));
  }
  if (data_end != data_size)
    Fail(source, std::to_string(data_size - data_end) + " trailing bytes after the last tensor");
  return f;
}

PolicyFile ReadPolicyFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("policy file " + path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParsePolicyFile(ss.str(), path);
}

std::string SerializePolicyFile(const PolicyFile& f) {
  json h;
  h["architecture"] = f.architecture;
  h["activation"] = f.activation;
  h["obs_dim"] = f.obs_dim;
  h["action_dim"] = f.action_dim;
  h["hidden_size"] = f.hidden_size;
  h["encoder_layers"] = f.encoder_layers;
  h["obs_layout"] = json::array();
  for (const auto& o : f.obs_layout) h["obs_layout"].push_back({{"name", o.name}, {"dim", o.dim}});
  if (f.obs_mean.empty()) {
    h["obs_normalization"] = nullptr;
  } else {
    h["obs_normalization"] = {{"mean", f.obs_mean}, {"std", f.obs_std}, {"clip", f.obs_clip}};
  }
  h["config_hash"] = f.config_hash;
  h["policy_version"] = f.policy_version;
  // Written only when set, so that a file of the paper's actor keeps the bytes it always had.
  if (f.action_base != "none") h["action_base"] = f.action_base;
  h["tensors"] = json::array();
  std::uint64_t offset = 0;
  for (const auto& t : f.tensors) {
    h["tensors"].push_back({{"name", t.name}, {"shape", t.shape}, {"offset", offset}});
    offset += t.data.size() * sizeof(float);
  }
  const std::string header = h.dump();
  std::string out(kPolicyMagic, 8);
  AppendU32Le(out, kPolicyFormatVersion);
  AppendU32Le(out, static_cast<std::uint32_t>(header.size()));
  out += header;
  for (const auto& t : f.tensors)
    out.append(reinterpret_cast<const char*>(t.data.data()), t.data.size() * sizeof(float));
  AppendU32Le(out, Crc32(out));
  return out;
}

}  // namespace datri::agents
