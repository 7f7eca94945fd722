#include <gtest/gtest.h>

#include <cmath>

#include "agents/core/detection.h"
#include "agents/core/frames.h"

namespace datri::agents {
namespace {

struct Fixture {
  AgentConfig cfg;
  AgentState s;  // at the origin, looking east
  CameraPose pose = CameraPoseFromState(s);
  Intrinsics intr = IntrinsicsAtZoom(cfg.camera, 1.0);
};

TEST(DetectionTest, ReasonsMatchGeometry) {
  Fixture f;
  Rng rng(1);
  auto det = [&](const Eigen::Vector3d& p) {
    return Detect(f.pose, f.intr, p, f.cfg.camera, f.cfg.detection, 0.0, 0.0, rng);
  };
  EXPECT_EQ(det({-20, 0, 0}).reason, DetectionReason::kBehind);
  EXPECT_EQ(det({20, 30, 0}).reason, DetectionReason::kOutOfFov);  // 56 deg off axis
  // Hand computation: box side f*0.5/d >= 3 px  <=>  d <= 1108.51*0.5/3 = 184.75 m.
  EXPECT_EQ(det({184.0, 0, 0}).reason, DetectionReason::kOk);
  EXPECT_EQ(det({186.0, 0, 0}).reason, DetectionReason::kTooSmall);
  EXPECT_EQ(det({401.0, 0, 0}).reason, DetectionReason::kTooFar);
  // With zoom 5, the target at 300 m is big enough.
  f.intr = IntrinsicsAtZoom(f.cfg.camera, 5.0);
  const Detection d = det({300.0, 0, 0});
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.w_px, 5 * 1108.5125168 * 0.5 / 300.0, 1e-6);
  EXPECT_NEAR(d.area_norm, d.w_px * d.h_px / (1280.0 * 720.0), 1e-15);
  // Zero noise: the centre is the exact projection (principal point, on the axis).
  EXPECT_NEAR(d.u, 640.0, 1e-9);
  EXPECT_NEAR(d.v, 360.0, 1e-9);
}

// Monte Carlo: the centre noise std equals pixel_sigma_px * scale, the miss rate equals
// miss_probability * scale, within 5 standard errors of the estimators.
void CheckStatistics(double noise_scale, double miss_scale) {
  Fixture f;
  f.intr = IntrinsicsAtZoom(f.cfg.camera, 2.0);
  const Eigen::Vector3d p_WT(80.0, 10.0, -5.0);
  const Projection truth = Project(f.pose, f.intr, p_WT);
  Rng rng(42);
  const int n = 40000;
  int missed = 0, valid = 0;
  double su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
  for (int i = 0; i < n; ++i) {
    const Detection d =
        Detect(f.pose, f.intr, p_WT, f.cfg.camera, f.cfg.detection, noise_scale, miss_scale, rng);
    if (d.reason == DetectionReason::kMissed) {
      ++missed;
      continue;
    }
    ASSERT_TRUE(d.valid);
    ++valid;
    const double du = d.u - truth.uv.x(), dv = d.v - truth.uv.y();
    su += du;
    sv += dv;
    suu += du * du;
    svv += dv * dv;
    suv += du * dv;
  }
  const double p = f.cfg.detection.miss_probability * miss_scale;
  const double rate = static_cast<double>(missed) / n;
  EXPECT_NEAR(rate, p, 5.0 * std::sqrt(std::max(p * (1 - p), 1e-12) / n) + 1e-12);
  const double sigma = f.cfg.detection.pixel_sigma_px * noise_scale;
  const double m = valid;
  const double std_u = std::sqrt(suu / m - (su / m) * (su / m));
  const double std_v = std::sqrt(svv / m - (sv / m) * (sv / m));
  const double tol = 5.0 * sigma / std::sqrt(2.0 * m) + 1e-12;  // std error of a sample std
  EXPECT_NEAR(std_u, sigma, tol);
  EXPECT_NEAR(std_v, sigma, tol);
  EXPECT_NEAR(su / m, 0.0, 5.0 * sigma / std::sqrt(m) + 1e-12);
  EXPECT_NEAR(suv / m, 0.0, 5.0 * sigma * sigma / std::sqrt(m) + 1e-12);  // independent axes
}

TEST(DetectionTest, NoiseStdAndMissRateMatchConfiguration) { CheckStatistics(1.0, 1.0); }
TEST(DetectionTest, NoiseAndMissScaleWithCurriculum) { CheckStatistics(0.5, 0.4); }
TEST(DetectionTest, NoNoiseNoMissAtScaleZero) { CheckStatistics(0.0, 0.0); }

TEST(DetectionTest, RandomStreamDoesNotDependOnOutcome) {
  Fixture f;
  Rng a(9), b(9);
  Detect(f.pose, f.intr, {-10, 0, 0}, f.cfg.camera, f.cfg.detection, 1, 1, a);  // behind
  Detect(f.pose, f.intr, {50, 0, 0}, f.cfg.camera, f.cfg.detection, 1, 1, b);   // valid
  EXPECT_EQ(a(), b());
}

TEST(DetectionTest, FeaturesNormaliseCentreAndArea) {
  const CameraConfig cam;
  Detection d;
  d.valid = true;
  d.u = 960.0;  // 3/4 of the width
  d.v = 90.0;   // 1/8 of the height
  d.area_norm = 0.01;
  const DetectionFeatures f = MakeDetectionFeatures(d, cam);
  EXPECT_DOUBLE_EQ(f.u_norm, 0.5);
  EXPECT_DOUBLE_EQ(f.v_norm, -0.75);
  EXPECT_DOUBLE_EQ(f.area_norm, 0.01);
  EXPECT_EQ(f.valid, 1.0);
  d.u = 1300.0;  // noisy centre beyond the edge: clamped
  EXPECT_EQ(MakeDetectionFeatures(d, cam).u_norm, 1.0);
  d.valid = false;
  const DetectionFeatures z = MakeDetectionFeatures(d, cam);
  EXPECT_EQ(z.valid, 0.0);
  EXPECT_EQ(z.u_norm, 0.0);
  EXPECT_EQ(z.area_norm, 0.0);
}

}  // namespace
}  // namespace datri::agents
