// Per-call cost of triangulation with and without covariance, against OpenCV's linear
// two-view triangulation on the same inputs; the tracker's cost per 30 Hz step.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <array>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "agents/core/base/rng.h"
#include "estimator/core/camera_observation.h"
#include "estimator/core/opencv_reference.h"
#include "estimator/core/tracker.h"
#include "estimator/core/triangulation.h"

namespace {

using datri::estimator::CameraObservation;
using datri::estimator::CovarianceModel;
using datri::estimator::EstimatorConfig;

constexpr double kF0 = 1108.5;
constexpr int kScenes = 256;

CameraObservation LookAt(const Eigen::Vector3d& p_WC, const Eigen::Vector3d& aim) {
  CameraObservation c;
  const Eigen::Vector3d z = (aim - p_WC).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  c.R_WC.col(0) = x;
  c.R_WC.col(1) = z.cross(x);
  c.R_WC.col(2) = z;
  c.p_WC = p_WC;
  c.fx = c.fy = kF0;
  c.cx = 640.0;
  c.cy = 360.0;
  return c;
}

// kScenes random scenes of `n` cameras around a target, with noisy detections.
std::vector<std::array<CameraObservation, 8>> MakeScenes(int n) {
  datri::Rng rng(42);
  std::vector<std::array<CameraObservation, 8>> scenes(kScenes);
  for (auto& s : scenes) {
    const Eigen::Vector3d t(rng.Uniform(-50, 50), rng.Uniform(-50, 50), rng.Uniform(10, 80));
    for (int i = 0; i < n; ++i) {
      const double az = rng.Uniform(0, 6.28);
      const Eigen::Vector3d p = t + Eigen::Vector3d(80 * std::cos(az), 80 * std::sin(az),
                                                    rng.Uniform(-20, 20));
      s[i] = LookAt(p, t + Eigen::Vector3d(rng.Normal(0, 2), rng.Normal(0, 2), 0));
      s[i].uv = datri::estimator::Project(s[i], t) + Eigen::Vector2d(rng.Normal(0, 2), rng.Normal(0, 2));
    }
  }
  return scenes;
}

void BM_TriangulateMultiSource(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto scenes = MakeScenes(n);
  const EstimatorConfig config;
  int k = 0;
  for (auto _ : state) {
    const auto r = datri::estimator::Triangulate(std::span(scenes[k].data(), n), config,
                                                 CovarianceModel::kMultiSource);
    benchmark::DoNotOptimize(r);
    k = (k + 1) % kScenes;
  }
}
BENCHMARK(BM_TriangulateMultiSource)->Arg(2)->Arg(4);

void BM_TriangulateAngularOnly(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto scenes = MakeScenes(n);
  const EstimatorConfig config;
  int k = 0;
  for (auto _ : state) {
    const auto r = datri::estimator::Triangulate(std::span(scenes[k].data(), n), config,
                                                 CovarianceModel::kAngularOnly);
    benchmark::DoNotOptimize(r);
    k = (k + 1) % kScenes;
  }
}
BENCHMARK(BM_TriangulateAngularOnly)->Arg(2);

void BM_TriangulateRaysOnly(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto scenes = MakeScenes(n);
  const EstimatorConfig config;
  int k = 0;
  for (auto _ : state) {
    const auto r = datri::estimator::TriangulateRays(std::span(scenes[k].data(), n), config);
    benchmark::DoNotOptimize(r);
    k = (k + 1) % kScenes;
  }
}
BENCHMARK(BM_TriangulateRaysOnly)->Arg(2)->Arg(4);

// cv::triangulatePoints (linear DLT) on the same two-view inputs, one point per call; the
// projection matrices are built outside the timed loop.
void BM_OpenCvTriangulatePoints(benchmark::State& state) {
  const auto scenes = MakeScenes(2);
  std::vector<std::array<cv::Mat, 2>> proj(kScenes);
  std::vector<std::array<cv::Mat, 2>> pts(kScenes);
  for (int s = 0; s < kScenes; ++s)
    for (int i = 0; i < 2; ++i) {
      const CameraObservation& c = scenes[s][i];
      proj[s][i] = datri::estimator::ProjectionMatrix(c);
      pts[s][i] = (cv::Mat_<double>(2, 1) << c.uv.x(), c.uv.y());
    }
  cv::Mat out;
  int k = 0;
  for (auto _ : state) {
    cv::triangulatePoints(proj[k][0], proj[k][1], pts[k][0], pts[k][1], out);
    benchmark::DoNotOptimize(out.data);
    k = (k + 1) % kScenes;
  }
}
BENCHMARK(BM_OpenCvTriangulatePoints);

// One 30 Hz step of the tracker with C = 2 cameras, each giving a new measurement every step,
// the second one step late (so every step inserts out of order and replays one entry), then
// the query at the step's time. The target circles at 2 m/s (radius 20 m); the track runs on
// for the whole benchmark (its buffer full, as in a long episode).
void BM_TrackerStep(benchmark::State& state) {
  const bool out_of_order = state.range(0) != 0;
  const Eigen::Vector3d aim(0, 0, 30);
  const std::array<CameraObservation, 2> base = {LookAt({-70, -20, 25}, aim),
                                                 LookAt({60, -50, 35}, aim)};
  datri::Rng rng(5);
  datri::estimator::TargetTracker tracker;
  tracker.Initialize(aim, Eigen::Matrix3d::Identity(), 0.0);
  constexpr double kDt = 1.0 / 30.0;
  // Measurements are made outside the timed region in batches.
  constexpr int kBatch = 4096;
  std::vector<std::array<CameraObservation, 2>> batch(kBatch);
  std::int64_t k = 0;
  auto fill = [&] {
    for (int b = 0; b < kBatch; ++b) {
      const double t = (k + b) * kDt;
      const Eigen::Vector3d p = aim + 20.0 * Eigen::Vector3d(std::cos(0.1 * t), std::sin(0.1 * t), 0);
      for (int c = 0; c < 2; ++c) {
        batch[b][c] = base[c];
        batch[b][c].uv = datri::estimator::Project(base[c], p) +
                         Eigen::Vector2d(rng.Normal(0, 2), rng.Normal(0, 2));
      }
    }
  };
  int b = kBatch;
  for (auto _ : state) {
    if (b == kBatch) {
      state.PauseTiming();
      fill();
      b = 0;
      state.ResumeTiming();
    }
    const double t = (k + 1) * kDt;
    tracker.Add(batch[b][0], t, 0);
    tracker.Add(batch[b][1], out_of_order ? t - kDt : t, 1);
    benchmark::DoNotOptimize(tracker.Query(t));
    ++b;
    ++k;
  }
  state.counters["active"] = tracker.Active() ? 1 : 0;
}
BENCHMARK(BM_TrackerStep)->Arg(0)->Arg(1)->ArgName("out_of_order");

}  // namespace

BENCHMARK_MAIN();
