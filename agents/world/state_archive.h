// Byte snapshots of plain simulator data, for checkpoints that resume a run bit-identically.
//
// Only plain data goes in: trivially copyable types, and the structs of fixed-size Eigen
// members that are declared Bitwise below (Eigen's fixed-size matrices are arrays of scalars
// without pointers, but they do not satisfy std::is_trivially_copyable). Each value is preceded
// by its size, so a snapshot from a build with another layout is refused instead of misread.
// A snapshot is meant for the same build and configuration, not as an exchange format.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "agents/core/agent_state.h"
#include "agents/core/observation.h"
#include "estimator/core/triangulation.h"
#include "target/core/target_motion.h"

namespace datri::world {

template <typename T>
struct Bitwise : std::is_trivially_copyable<T> {};
template <> struct Bitwise<agents::AgentState> : std::true_type {};
template <> struct Bitwise<agents::AgentView> : std::true_type {};
template <> struct Bitwise<estimator::TriangulationResult> : std::true_type {};
template <> struct Bitwise<target::TargetMotion> : std::true_type {};
// EstimatorScore holds a TriangulationResult (fixed-size Eigen members) and plain counts.
struct EstimatorScore;
template <> struct Bitwise<EstimatorScore> : std::true_type {};
// TrackState holds the tracker (its configuration, fixed-size Eigen members, a fixed ring of
// entries) and plain counts.
struct TrackState;
template <> struct Bitwise<TrackState> : std::true_type {};
template <typename T, std::size_t N>
struct Bitwise<std::array<T, N>> : Bitwise<T> {};

class StateWriter {
 public:
  explicit StateWriter(std::string* out) : out_(out) {}
  template <typename T>
  void Put(const T& v) {
    static_assert(Bitwise<T>::value, "only plain data goes into a state snapshot");
    PutRaw(&v, sizeof(T), 1);
  }
  template <typename T>
  void PutVector(const std::vector<T>& v) {
    static_assert(Bitwise<T>::value, "only plain data goes into a state snapshot");
    PutRaw(v.data(), sizeof(T), v.size());
  }

 private:
  void PutRaw(const void* p, std::size_t size, std::size_t count) {
    const std::uint64_t header[2] = {size, count};
    out_->append(reinterpret_cast<const char*>(header), sizeof(header));
    out_->append(static_cast<const char*>(p), size * count);
  }
  std::string* out_;
};

// Every Get returns false (and leaves the target unchanged) when the next value's size or
// count differs or the bytes run out; ok() stays false from then on.
class StateReader {
 public:
  explicit StateReader(std::string_view in) : in_(in) {}
  template <typename T>
  bool Get(T& v) {
    static_assert(Bitwise<T>::value, "only plain data comes from a state snapshot");
    return GetRaw(&v, sizeof(T), 1);
  }
  // The vector must already have the expected length (the configuration fixes it).
  template <typename T>
  bool GetVector(std::vector<T>& v) {
    static_assert(Bitwise<T>::value, "only plain data comes from a state snapshot");
    return GetRaw(v.data(), sizeof(T), v.size());
  }
  bool ok() const { return ok_; }
  bool done() const { return ok_ && pos_ == in_.size(); }

 private:
  bool GetRaw(void* p, std::size_t size, std::size_t count) {
    std::uint64_t header[2];
    if (!ok_ || in_.size() - pos_ < sizeof(header)) return ok_ = false;
    std::memcpy(header, in_.data() + pos_, sizeof(header));
    if (header[0] != size || header[1] != count || in_.size() - pos_ - sizeof(header) < size * count)
      return ok_ = false;
    pos_ += sizeof(header);
    std::memcpy(p, in_.data() + pos_, size * count);
    pos_ += size * count;
    return true;
  }
  std::string_view in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace datri::world
