// The PPO update's parts on tensors, forward and backward, at the default update's minibatch
// (sequence_length 32, 512 chunks: 256 worlds x 2 agents x 64 steps / 32 / 2 minibatches).
//   ppo_bench --benchmark_min_time=1
// BM_ActionLogProb/A: the clipped-Gaussian log-probability with A % of the components at a
// bound (the tails are evaluated only there); BM_GaussianLogProb: the plain density, for scale
// (both on one torch thread).
// BM_ActorSequence/N: the GRU actor over the chunk (encoder, unrolled GRU, head) on N torch
// threads; gemm_flops counts its matrix products (forward and backward), so the rate says how
// near the update runs to what the machine's products give.
// BM_Matmul/R/N: one [R x H] x [H x 3H] product, H = gru_hidden (the GRU's gate shape: R = 16384
// the input projection of the whole chunk, R = 512 the hidden product of one step) on N torch
// threads.
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include "trainer/core/config.h"
#include "trainer/core/networks.h"
#include "trainer/core/ppo_loss.h"

namespace datri::trainer {
namespace {

constexpr int64_t kL = 32, kChunks = 512, kDims = 7;

torch::Tensor ActionsWithAtoms(double share) {
  torch::Tensor a = torch::empty({kL, kChunks, kDims}).uniform_(-0.99, 0.99);
  const torch::Tensor at = torch::rand({kL, kChunks, kDims}) < share;
  return torch::where(at, torch::where(a > 0, 1.0f, -1.0f), a);
}

void BM_ActionLogProb(benchmark::State& state) {
  torch::set_num_threads(1);
  torch::manual_seed(1);
  const torch::Tensor a = ActionsWithAtoms(static_cast<double>(state.range(0)) / 100.0);
  const torch::Tensor mean = torch::randn({kL, kChunks, kDims}).requires_grad_(true);
  const torch::Tensor log_std = torch::full({kDims}, -0.7).requires_grad_(true);
  for (auto _ : state) {
    ActionLogProb(a, mean, log_std).sum().backward();
    benchmark::DoNotOptimize(mean.grad().data_ptr<float>());
  }
}
BENCHMARK(BM_ActionLogProb)->Arg(0)->Arg(10)->Arg(30)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_GaussianLogProb(benchmark::State& state) {
  torch::set_num_threads(1);
  torch::manual_seed(1);
  const torch::Tensor a = ActionsWithAtoms(0.1);
  const torch::Tensor mean = torch::randn({kL, kChunks, kDims}).requires_grad_(true);
  const torch::Tensor log_std = torch::full({kDims}, -0.7).requires_grad_(true);
  for (auto _ : state) {
    const torch::Tensor z = (a - mean) * torch::exp(-log_std);
    (-0.5 * z * z - log_std - 0.5 * kLog2Pi).sum(-1).sum().backward();
    benchmark::DoNotOptimize(mean.grad().data_ptr<float>());
  }
}
BENCHMARK(BM_GaussianLogProb)->Unit(benchmark::kMillisecond);

void BM_ActorSequence(benchmark::State& state) {
  torch::set_num_threads(static_cast<int>(state.range(0)));
  torch::manual_seed(1);
  const TrainConfig c;
  const int64_t obs_dim = 44;
  Actor actor(obs_dim, c);
  const torch::Tensor obs = torch::randn({kL, kChunks, obs_dim});
  const torch::Tensor starts = (torch::rand({kL, kChunks}) < 1.0 / 300).to(torch::kFloat32);
  const torch::Tensor h0 = torch::zeros({kChunks, c.gru_hidden});
  for (auto _ : state) {
    actor->zero_grad();
    actor->Sequence(obs, starts, h0).sum().backward();
    benchmark::DoNotOptimize(actor->log_std.data_ptr<float>());
  }
  // Multiply-adds per sample of the forward products; the backward pass does two products per
  // forward one (input and weight gradients) except the first layer's input gradient (the
  // observation needs none). Two flops per multiply-add.
  const double w = c.encoder_width, h = c.gru_hidden;
  const double first = obs_dim * w;
  const double fwd = first + (c.encoder_layers - 1) * w * w + w * 3 * h + h * 3 * h + h * kDims;
  const double flops = 2.0 * (3.0 * fwd - first) * static_cast<double>(kL * kChunks);
  state.counters["gemm_flops"] = benchmark::Counter(
      flops * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ActorSequence)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_Matmul(benchmark::State& state) {
  const int64_t rows = state.range(0), h = TrainConfig{}.gru_hidden;
  torch::set_num_threads(static_cast<int>(state.range(1)));
  torch::manual_seed(1);
  const torch::Tensor x = torch::randn({rows, h});
  const torch::Tensor w = torch::randn({3 * h, h});
  for (auto _ : state) {
    const torch::Tensor y = torch::mm(x, w.t());
    benchmark::DoNotOptimize(y.data_ptr<float>());
  }
  state.counters["gemm_flops"] = benchmark::Counter(
      2.0 * static_cast<double>(rows * h * 3 * h) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Matmul)
    ->Args({kL * kChunks, 1})
    ->Args({kChunks, 1})
    ->Args({kL * kChunks, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace datri::trainer

BENCHMARK_MAIN();
