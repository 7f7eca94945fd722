// A vector of at most N elements held in place (no allocation) whose unused slots are never
// constructed. Per-step scratch arrays sized for the largest team (agents::kMaxAgents) then
// cost what the team uses: std::array<T, N> would construct all N, and types with member
// initializers (camera observations, records) would be written in full on every call.
#pragma once

#include <cstddef>
#include <new>
#include <utility>

#include "agents/core/base/assert.h"

namespace datri {

template <class T, std::size_t N>
class InlineVector {
 public:
  InlineVector() = default;
  // `n` default-constructed elements.
  explicit InlineVector(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) emplace_back();
  }
  InlineVector(const InlineVector&) = delete;
  InlineVector& operator=(const InlineVector&) = delete;
  ~InlineVector() { truncate(0); }

  template <class... Args>
  T& emplace_back(Args&&... args) {
    DATRI_ASSERT(size_ < N, "InlineVector: capacity exceeded");
    T* p = ::new (static_cast<void*>(storage_ + size_ * sizeof(T))) T(std::forward<Args>(args)...);
    ++size_;
    return *p;
  }
  void push_back(const T& v) { emplace_back(v); }
  // Keeps the first n elements (n <= size()).
  void truncate(std::size_t n) {
    while (size_ > n) data()[--size_].~T();
  }

  T* data() { return std::launder(reinterpret_cast<T*>(storage_)); }
  const T* data() const { return std::launder(reinterpret_cast<const T*>(storage_)); }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T& operator[](std::size_t i) { return data()[i]; }
  const T& operator[](std::size_t i) const { return data()[i]; }
  T* begin() { return data(); }
  T* end() { return data() + size_; }

 private:
  alignas(T) std::byte storage_[N * sizeof(T)];
  std::size_t size_ = 0;
};

}  // namespace datri
