#include "trainer/core/sequence_batching.h"

#include <algorithm>
#include <stdexcept>

namespace datri::trainer {

TrackLayout TrackLayout::Interleaved(int steps, int tracks) {
  TrackLayout l;
  l.interleaved_ = true;
  l.length_.assign(static_cast<std::size_t>(tracks), steps);
  return l;
}

TrackLayout TrackLayout::Concatenated(const std::vector<int>& lengths) {
  TrackLayout l;
  l.length_ = lengths;
  std::int64_t next = 0;
  for (int n : lengths) {
    if (n < 1) throw std::invalid_argument("TrackLayout: every track needs at least one step");
    l.offset_.push_back(next);
    next += n;
  }
  return l;
}

std::vector<ChunkRef> RolloutChunks(int steps, int tracks, int length) {
  if (length < 1 || steps % length != 0)
    throw std::invalid_argument("RolloutChunks: the chunk length must divide the rollout");
  std::vector<ChunkRef> out;
  out.reserve(static_cast<std::size_t>(steps / length) * tracks);
  for (int t0 = 0; t0 < steps; t0 += length)
    for (int b = 0; b < tracks; ++b) out.push_back({b, t0});
  return out;
}

std::vector<ChunkRef> TrackChunks(const TrackLayout& layout, int length) {
  if (length < 1) throw std::invalid_argument("TrackChunks: chunk length must be positive");
  std::vector<ChunkRef> out;
  for (int q = 0; q < layout.tracks(); ++q)
    for (int t0 = 0; t0 < layout.length(q); t0 += length) out.push_back({q, t0});
  return out;
}

namespace {

// Copies `width` floats of step i of `src` to entry j of `dst` (no-op for a missing field).
void CopyStep(const float* src, int width, std::int64_t i, std::vector<float>& dst,
              std::size_t j) {
  if (src == nullptr || width == 0) return;
  std::copy_n(src + i * width, width, dst.begin() + static_cast<std::ptrdiff_t>(j * width));
}

}  // namespace

ChunkBatch GatherChunks(const TrackLayout& layout, const std::vector<ChunkRef>& chunks,
                        int length, const StepArrays& s) {
  ChunkBatch b;
  b.length = length;
  b.chunks = static_cast<int>(chunks.size());
  b.obs_dim = s.obs_dim;
  b.state_dim = s.state_dim;
  b.action_dim = s.action_dim;
  b.hidden_dim = s.hidden_dim;
  for (const ChunkRef& c : chunks)
    b.masked = b.masked || c.t0 + length > layout.length(c.track);
  const std::size_t entries = static_cast<std::size_t>(length) * b.chunks;
  b.obs.assign(entries * s.obs_dim, 0.0f);
  b.state.assign(entries * s.state_dim, 0.0f);
  b.actions.assign(entries * s.action_dim, 0.0f);
  for (auto* v : {&b.log_probs, &b.starts, &b.advantages, &b.returns, &b.values})
    v->assign(entries, 0.0f);
  if (b.masked) b.mask.assign(entries, 0.0f);
  if (s.expert) b.expert.assign(entries * s.action_dim, 0.0f);
  if (s.base) b.base.assign(entries * s.action_dim, 0.0f);
  b.h0.assign(static_cast<std::size_t>(b.chunks) * s.hidden_dim, 0.0f);
  for (int c = 0; c < b.chunks; ++c) {
    const ChunkRef& ref = chunks[static_cast<std::size_t>(c)];
    CopyStep(s.hidden, s.hidden_dim, layout.Index(ref.track, ref.t0), b.h0,
             static_cast<std::size_t>(c));
    const int valid = std::min(length, layout.length(ref.track) - ref.t0);
    for (int l = 0; l < valid; ++l) {
      const std::int64_t i = layout.Index(ref.track, ref.t0 + l);
      const std::size_t j = static_cast<std::size_t>(l) * b.chunks + c;
      CopyStep(s.obs, s.obs_dim, i, b.obs, j);
      CopyStep(s.state, s.state_dim, i, b.state, j);
      CopyStep(s.actions, s.action_dim, i, b.actions, j);
      CopyStep(s.expert, s.action_dim, i, b.expert, j);
      CopyStep(s.base, s.action_dim, i, b.base, j);
      CopyStep(s.log_probs, 1, i, b.log_probs, j);
      CopyStep(s.starts, 1, i, b.starts, j);
      CopyStep(s.advantages, 1, i, b.advantages, j);
      CopyStep(s.returns, 1, i, b.returns, j);
      CopyStep(s.values, 1, i, b.values, j);
      if (b.masked) b.mask[j] = 1.0f;
    }
  }
  return b;
}

}  // namespace datri::trainer
