// The policy file a trained actor travels in, from the trainer to deployed agents. Readable
// without torch. Layout (all integers little-endian):
//   bytes 0..7   magic "DATRIPOL"
//   bytes 8..11  uint32 format version (kPolicyFormatVersion)
//   bytes 12..15 uint32 header length L in bytes
//   bytes 16..   L bytes of UTF-8 JSON header:
//     {"architecture": "gru"|"mlp", "activation": "tanh"|"relu", "obs_dim": O, "action_dim": 7,
//      "hidden_size": H (GRU units, 0 for mlp), "encoder_layers": K,
//      "obs_layout": [{"name": "...", "dim": d}, ...]            (may be empty)
//      "obs_normalization": null | {"mean": [O], "std": [O], "clip": c},
//      "config_hash": "16 hex digits", "policy_version": n,
//      "action_base": "scripted"                                  (optional; absent = "none")
//      "tensors": [{"name": "...", "shape": [..], "offset": bytes from data start}, ...]}
//   then the data section: raw float32 tensors, row-major, at their offsets, ending at the end
//   of the last tensor;
//   then (format 2) 4 bytes: uint32 CRC-32 (IEEE) of every byte before it.
// Format 1 (no checksum) is still read. Every value must be finite.
// Tensors: encoder.{i}.weight [out, in], encoder.{i}.bias [out] for i < K (activation after each);
// gru only: gru.weight_ih [3H, in], gru.weight_hh [3H, H], gru.bias_ih [3H], gru.bias_hh [3H]
// (gate order r, z, n as in torch); head.weight [7, last], head.bias [7]; log_std [7].
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace datri::agents {

inline constexpr char kPolicyMagic[8] = {'D', 'A', 'T', 'R', 'I', 'P', 'O', 'L'};
inline constexpr std::uint32_t kPolicyFormatVersion = 2;       // written
inline constexpr std::uint32_t kPolicyFormatWithoutChecksum = 1;  // still read

struct PolicyTensor {
  std::string name;
  std::vector<std::int64_t> shape;
  std::vector<float> data;  // row-major, product(shape) values

  bool operator==(const PolicyTensor&) const = default;
};

struct PolicyObsField {
  std::string name;
  int dim = 0;
};

struct PolicyFile {
  std::string architecture = "gru";  // "gru" | "mlp"
  std::string activation = "tanh";   // "tanh" | "relu"
  int obs_dim = 0;
  int action_dim = 7;
  int hidden_size = 0;               // GRU units; 0 for mlp
  int encoder_layers = 0;            // dense layers before the GRU (or before the head for mlp)
  std::vector<PolicyObsField> obs_layout;
  std::vector<float> obs_mean;       // empty: identity normalisation
  std::vector<float> obs_std;
  float obs_clip = 0.0f;             // normalised obs clipped to [-clip, clip]; 0: no clip
  std::string config_hash;
  std::int64_t policy_version = 0;
  // What the actor's Gaussian mean is added to: "none" (the mean is the action, the paper's
  // actor) or "scripted" (a residual policy: the mean is a correction to the scripted
  // controller's action, agents/core/scripted_policy.h, computed by whoever runs the policy).
  std::string action_base = "none";
  std::vector<PolicyTensor> tensors;

  // The tensor with this name; throws std::runtime_error naming it when absent.
  const PolicyTensor& Tensor(std::string_view name) const;
};

// Parses a policy file; throws std::runtime_error naming `source` and what is wrong (magic,
// version, header, truncated data, ...). Shapes are checked by the policy loaders.
PolicyFile ParsePolicyFile(std::string_view bytes, std::string_view source = "<memory>");
PolicyFile ReadPolicyFile(const std::string& path);

// The file's bytes for a PolicyFile (used by the trainer's writer and by tests).
std::string SerializePolicyFile(const PolicyFile& file);

}  // namespace datri::agents
