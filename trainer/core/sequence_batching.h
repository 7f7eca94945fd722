// Cutting per-step training data into chunks for truncated BPTT, shared by the rollout update
// (every track T steps long, T a multiple of L) and the online update (tracks of any length, the
// last chunk of each padded). No torch: plain buffers in, plain buffers out.
//
// A track is one agent's consecutive steps (possibly spanning several episodes in a rollout).
// A chunk is L consecutive steps of one track starting at t0; the actor starts the chunk from the
// hidden state stored for step t0 and resets it to zero before every step flagged as an episode
// start. Batch entries are time-major: entry (l, c) is step t0 + l of chunk c, at l * K + c.
#pragma once

#include <cstdint>
#include <vector>

namespace datri::trainer {

// Where step t of track q lives in the flat per-step arrays.
class TrackLayout {
 public:
  // A rollout: B tracks of T steps stored time-major, step t of track b at t * B + b.
  static TrackLayout Interleaved(int steps, int tracks);
  // Tracks stored one after another, each with its own length (all >= 1).
  static TrackLayout Concatenated(const std::vector<int>& lengths);

  int tracks() const { return static_cast<int>(length_.size()); }
  int length(int q) const { return length_[static_cast<std::size_t>(q)]; }
  std::int64_t Index(int q, int t) const {
    return interleaved_ ? static_cast<std::int64_t>(t) * tracks() + q
                        : offset_[static_cast<std::size_t>(q)] + t;
  }

 private:
  bool interleaved_ = false;
  std::vector<int> length_;
  std::vector<std::int64_t> offset_;  // first step of each track (Concatenated)
};

struct ChunkRef {
  int track = 0;
  int t0 = 0;  // first step of the chunk in its track
};

// Rollout chunks in the order k * B + b (chunk k of track b), T a multiple of L.
std::vector<ChunkRef> RolloutChunks(int steps, int tracks, int length);
// Chunks of each track in turn, every L steps from its first; a track of n steps gives
// ceil(n / L) chunks, the last one padded when L does not divide n.
std::vector<ChunkRef> TrackChunks(const TrackLayout& layout, int length);

// The per-step arrays a batch is gathered from, indexed by TrackLayout::Index. Widths are per
// step; a null pointer leaves that field out (expert: no expert term; hidden with width 0).
struct StepArrays {
  int obs_dim = 0, state_dim = 0, action_dim = 0, hidden_dim = 0;
  const float* obs = nullptr;        // normalised observations [steps * obs_dim]
  const float* state = nullptr;      // normalised critic states [steps * state_dim]
  const float* actions = nullptr;    // [steps * action_dim]
  const float* log_probs = nullptr;  // behaviour log-probabilities [steps]
  const float* starts = nullptr;     // 1: hidden state reset before this step [steps]
  const float* advantages = nullptr, *returns = nullptr, *values = nullptr;  // [steps]
  const float* hidden = nullptr;     // the actor's input hidden state of each step [steps * H]
  const float* expert = nullptr;     // expert actions [steps * action_dim] or null
  const float* base = nullptr;       // residual policy: the mean's offset [steps * action_dim]
};

// Chunks [L, K, ...] gathered from StepArrays; padded entries (past a track's end) are zero and
// have mask 0.
struct ChunkBatch {
  int length = 0;       // L
  int chunks = 0;       // K
  bool masked = false;  // some entry is padding; false: mask is empty and every entry is valid
  int obs_dim = 0, state_dim = 0, action_dim = 0, hidden_dim = 0;
  std::vector<float> obs, state, actions, log_probs, starts, advantages, returns, values;
  std::vector<float> mask;    // [L * K] 1 valid, 0 padding (empty when !masked)
  std::vector<float> h0;      // [K * H] hidden state at each chunk's first step
  std::vector<float> expert;  // [L * K * action_dim] or empty
  std::vector<float> base;    // [L * K * action_dim] or empty
};

ChunkBatch GatherChunks(const TrackLayout& layout, const std::vector<ChunkRef>& chunks,
                        int length, const StepArrays& steps);

}  // namespace datri::trainer
