// Persistent worker threads that run a function over contiguous chunks of [0, n). Dispatch does
// not allocate (the job is a function pointer and a context), so a vectorized Step that uses the
// pool stays allocation-free. Chunks are fixed by (n, threads), and each index is processed by
// exactly one thread, so results do not depend on the number of threads.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace datri::trainer {

class WorldPool {
 public:
  // threads <= 0: one per hardware core.
  explicit WorldPool(int threads);
  ~WorldPool();
  WorldPool(const WorldPool&) = delete;
  WorldPool& operator=(const WorldPool&) = delete;

  int threads() const { return threads_; }

  // Calls fn(ctx, begin, end) on every chunk and returns when all are done.
  using ChunkFn = void (*)(void* ctx, int begin, int end);
  void Run(int n, ChunkFn fn, void* ctx);

  template <typename F>
  void ParallelFor(int n, F& f) {
    Run(n, [](void* c, int b, int e) { (*static_cast<F*>(c))(b, e); }, &f);
  }

 private:
  void Worker(int index);
  void Chunk(int index, int* begin, int* end) const;

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable start_cv_, done_cv_;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  int n_ = 0;
  ChunkFn fn_ = nullptr;
  void* ctx_ = nullptr;
};

}  // namespace datri::trainer
