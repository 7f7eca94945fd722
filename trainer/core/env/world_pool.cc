#include "trainer/core/env/world_pool.h"

#include <algorithm>

namespace datri::trainer {

WorldPool::WorldPool(int threads)
    : threads_(threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency())) {
  for (int t = 1; t < threads_; ++t) workers_.emplace_back([this, t] { Worker(t); });
}

WorldPool::~WorldPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& w : workers_) w.join();
}

void WorldPool::Chunk(int index, int* begin, int* end) const {
  const int per = n_ / threads_, extra = n_ % threads_;
  *begin = index * per + std::min(index, extra);
  *end = *begin + per + (index < extra ? 1 : 0);
}

void WorldPool::Run(int n, ChunkFn fn, void* ctx) {
  if (threads_ == 1 || n <= 1) {
    fn(ctx, 0, n);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    n_ = n;
    fn_ = fn;
    ctx_ = ctx;
    pending_ = threads_ - 1;
    ++generation_;
  }
  start_cv_.notify_all();
  int b, e;
  Chunk(0, &b, &e);
  if (b < e) fn(ctx, b, e);
  std::unique_lock<std::mutex> lock(mu_);
  done_cv_.wait(lock, [this] { return pending_ == 0; });
}

void WorldPool::Worker(int index) {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    int b, e;
    Chunk(index, &b, &e);
    if (b < e) fn_(ctx_, b, e);
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (--pending_ == 0) done_cv_.notify_one();
    }
  }
}

}  // namespace datri::trainer
