#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "agents/core/dynamics.h"
#include "agents/core/frames.h"

namespace datri::agents {
namespace {

constexpr double kDt = 1.0 / 30.0;

Action Zero() { return Action{}; }

// With the acceleration limit inactive, v(t) = v_cmd (1 - exp(-t/tau)) exactly at every step.
TEST(DynamicsTest, VelocityFollowsAnalyticExponential) {
  const AgentConfig cfg;
  const DynamicsParams prm = NominalDynamicsParams(cfg);
  AgentState s;
  Action a = Zero();
  a[kActVx] = 0.3;   // 1.8 m/s: initial acceleration 6 m/s^2 < 8, limit never active
  a[kActVy] = -0.2;  // -1.2 m/s
  a[kActVz] = 0.5;   // 1.0 m/s
  const Eigen::Vector3d v_cmd(6.0 * 0.3, 6.0 * -0.2, 2.0 * 0.5);
  ASSERT_LT(v_cmd.norm() / 0.3, 8.0);
  Eigen::Vector3d p_expected = Eigen::Vector3d::Zero();
  for (int k = 1; k <= 90; ++k) {
    Step(s, a, prm, kDt);
    const double t = k * kDt;
    const Eigen::Vector3d v_ref = v_cmd * (1.0 - std::exp(-t / 0.3));
    EXPECT_NEAR((s.v_W - v_ref).norm(), 0.0, 1e-12) << "t=" << t;
    // Integral of the analytic velocity: v_cmd (t - tau (1 - exp(-t/tau))); trapezoid error
    // is O(dt^2) per unit time.
    p_expected = v_cmd * (t - 0.3 * (1.0 - std::exp(-t / 0.3)));
    EXPECT_NEAR((s.p_W - p_expected).norm(), 0.0, 2e-3) << "t=" << t;
  }
  // After 3 s = 10 tau the velocity has converged to scale * a.
  EXPECT_NEAR((s.v_W - v_cmd).norm(), 0.0, 1e-4 * v_cmd.norm());
}

TEST(DynamicsTest, AccelerationLimitRespectedAndSpeedReached) {
  const AgentConfig cfg;
  const DynamicsParams prm = NominalDynamicsParams(cfg);
  AgentState s;
  Action a = Zero();
  a[kActVx] = 1.0;
  a[kActVy] = -1.0;
  a[kActVz] = 1.0;
  const Eigen::Vector3d v_cmd(6.0, -6.0, 2.0);
  bool saturated = false;
  for (int k = 0; k < 150; ++k) {
    const Eigen::Vector3d v0 = s.v_W;
    Step(s, a, prm, kDt);
    const double accel = (s.v_W - v0).norm() / kDt;
    EXPECT_LE(accel, 8.0 + 1e-9);
    saturated = saturated || accel > 8.0 - 1e-9;
  }
  EXPECT_TRUE(saturated);  // the limit was the active constraint at the start
  EXPECT_NEAR((s.v_W - v_cmd).norm(), 0.0, 1e-3);
}

// Near the floor the closed loop is the linear system tau v' = (h - z)/2 - v, z' = v. The
// reference integrates it with RK4 at a step 100 times finer.
TEST(DynamicsTest, AltitudeFloorFollowsTheGuardOde) {
  AgentConfig cfg;
  cfg.dynamics.altitude_floor_m = 5.0;
  const DynamicsParams prm = NominalDynamicsParams(cfg);
  AgentState s;
  s.p_W = Eigen::Vector3d(0.0, 0.0, 7.0);  // 2 m above: the guard (-1 m/s) beats the -2 m/s command
  Action a = Zero();
  a[kActVz] = -1.0;
  double z = 7.0, v = 0.0;
  const auto deriv = [](double zz, double vv) {
    return std::array<double, 2>{vv, (0.5 * (5.0 - zz) - vv) / 0.3};
  };
  const double h = kDt / 100.0;
  for (int k = 1; k <= 450; ++k) {
    Step(s, a, prm, kDt);
    for (int j = 0; j < 100; ++j) {
      const auto k1 = deriv(z, v);
      const auto k2 = deriv(z + 0.5 * h * k1[0], v + 0.5 * h * k1[1]);
      const auto k3 = deriv(z + 0.5 * h * k2[0], v + 0.5 * h * k2[1]);
      const auto k4 = deriv(z + h * k3[0], v + h * k3[1]);
      z += h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
      v += h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    }
    // The step holds the guard's command over dt (zero-order hold): O(dt) deviation.
    EXPECT_NEAR(s.p_W.z(), z, 0.02) << "t=" << k * kDt;
    EXPECT_NEAR(s.v_W.z(), v, 0.05) << "t=" << k * kDt;
  }
  EXPECT_NEAR(s.p_W.z(), 5.0, 0.02);
}

TEST(DynamicsTest, AltitudeFloorStopsAFullDescentAndLiftsFromBelow) {
  AgentConfig cfg;
  cfg.dynamics.altitude_floor_m = 5.0;
  DynamicsParams prm = NominalDynamicsParams(cfg);
  prm.time_constant = 0.45;  // the slowest randomised lag: the least damped approach
  AgentState s;
  s.p_W = Eigen::Vector3d(0.0, 0.0, 20.0);
  Action a = Zero();
  a[kActVx] = 1.0;
  a[kActVz] = -1.0;
  double z_min = s.p_W.z();
  for (int k = 0; k < 600; ++k) {
    Step(s, a, prm, kDt);
    z_min = std::min(z_min, s.p_W.z());
  }
  EXPECT_GT(z_min, 5.0 - 0.02);
  EXPECT_NEAR(s.p_W.z(), 5.0, 1e-3);
  EXPECT_NEAR(s.v_W.x(), 6.0, 1e-3);  // horizontal flight is not touched

  // From below, a hover command climbs to the floor; above it the guard lets go (no setpoint).
  AgentState low;
  low.p_W = Eigen::Vector3d(0.0, 0.0, 1.0);
  double z_max = low.p_W.z();
  for (int k = 0; k < 600; ++k) {
    Step(low, Zero(), prm, kDt);
    z_max = std::max(z_max, low.p_W.z());
  }
  EXPECT_LT(z_max, 5.0 + 0.02);
  EXPECT_NEAR(low.p_W.z(), 5.0, 1e-2);
}

TEST(DynamicsTest, AltitudeFloorInactiveFarAboveIt) {
  AgentConfig with_floor;
  with_floor.dynamics.altitude_floor_m = 1.0;
  const DynamicsParams guarded = NominalDynamicsParams(with_floor);
  const DynamicsParams free = NominalDynamicsParams(AgentConfig{});
  AgentState a_state, b_state;
  a_state.p_W = b_state.p_W = Eigen::Vector3d(3.0, -2.0, 50.0);
  Action a = Zero();
  a[kActVz] = -1.0;
  a[kActVx] = 0.4;
  for (int k = 0; k < 300; ++k) {  // 10 s at 2 m/s: stays above 30 m, the guard never binds
    Step(a_state, a, guarded, kDt);
    Step(b_state, a, free, kDt);
  }
  EXPECT_EQ(a_state.p_W, b_state.p_W);
  EXPECT_EQ(a_state.v_W, b_state.v_W);
}

TEST(DynamicsTest, OutOfRangeActionsAreClipped) {
  const DynamicsParams prm = NominalDynamicsParams(AgentConfig{});
  AgentState s1, s2;
  Action big{5.0, -7.0, 3.0, 9.0, -4.0, 2.0, 10.0};
  Action clipped{1.0, -1.0, 1.0, 1.0, -1.0, 1.0, 1.0};
  Action sanitized = big;
  EXPECT_TRUE(SanitizeAction(sanitized));
  EXPECT_EQ(sanitized, clipped);
  for (int k = 0; k < 60; ++k) {
    EXPECT_EQ(Step(s1, big, prm, kDt), 0);
    Step(s2, clipped, prm, kDt);
  }
  EXPECT_EQ(s1.ToArray(), s2.ToArray());
}

TEST(DynamicsTest, NonFiniteActionRejectedAndReplacedByZero) {
  const DynamicsParams prm = NominalDynamicsParams(AgentConfig{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Action bad{nan, 0.5, -inf, 0.2, inf, 0.1, -0.3};
  Action ref{0.0, 0.5, 0.0, 0.2, 0.0, 0.1, -0.3};
  Action copy = bad;
  EXPECT_FALSE(SanitizeAction(copy));
  EXPECT_EQ(copy, ref);
  AgentState s1, s2;
  EXPECT_EQ(Step(s1, bad, prm, kDt), 3);
  Step(s2, ref, prm, kDt);
  EXPECT_EQ(s1.ToArray(), s2.ToArray());
  for (double x : s1.ToArray()) EXPECT_TRUE(std::isfinite(x));
}

TEST(DynamicsTest, GimbalAndZoomLimits) {
  const AgentConfig cfg;
  const DynamicsParams prm = NominalDynamicsParams(cfg);
  AgentState s;
  Action a = Zero();
  a[kActPanRate] = 1.0;   // 1.5 rad/s < rate limit 2
  a[kActTiltRate] = 1.0;
  a[kActZoomRate] = 1.0;  // 3 /s
  Step(s, a, prm, kDt);
  EXPECT_NEAR(s.pan, 1.5 * kDt, 1e-12);
  EXPECT_NEAR(s.tilt, 1.5 * kDt, 1e-12);
  EXPECT_NEAR(s.zoom, 1.0 + 3.0 * kDt, 1e-12);
  for (int k = 0; k < 300; ++k) Step(s, a, prm, kDt);
  EXPECT_DOUBLE_EQ(s.pan, DegToRad(170.0));
  EXPECT_DOUBLE_EQ(s.tilt, DegToRad(60.0));
  EXPECT_DOUBLE_EQ(s.zoom, 10.0);
  a[kActPanRate] = a[kActTiltRate] = a[kActZoomRate] = -1.0;
  for (int k = 0; k < 600; ++k) Step(s, a, prm, kDt);
  EXPECT_DOUBLE_EQ(s.pan, -DegToRad(170.0));
  EXPECT_DOUBLE_EQ(s.tilt, -DegToRad(90.0));
  EXPECT_DOUBLE_EQ(s.zoom, 1.0);

  // Rate limit: a scale above the limit is capped at 2 rad/s.
  DynamicsParams fast = prm;
  fast.action_scale[kActPanRate] = 5.0;
  AgentState g;
  Action p = Zero();
  p[kActPanRate] = 1.0;
  Step(g, p, fast, kDt);
  EXPECT_NEAR(g.pan, 2.0 * kDt, 1e-12);
}

TEST(DynamicsTest, YawStaysPureAndIntegratesRate) {
  const DynamicsParams prm = NominalDynamicsParams(AgentConfig{});
  AgentState s;
  Action a = Zero();
  a[kActYawRate] = 0.5;  // 0.5 rad/s
  const int steps = 300;  // 10 s: 5 rad, wraps past pi
  for (int k = 0; k < steps; ++k) Step(s, a, prm, kDt);
  EXPECT_NEAR(s.q_WB.x(), 0.0, 1e-15);
  EXPECT_NEAR(s.q_WB.y(), 0.0, 1e-15);
  EXPECT_NEAR(s.q_WB.norm(), 1.0, 1e-12);
  EXPECT_NEAR(WrapAngle(YawFromQuat(s.q_WB) - 0.5 * steps * kDt), 0.0, 1e-9);
  EXPECT_NEAR((s.omega_B - Eigen::Vector3d(0, 0, 0.5)).norm(), 0.0, 1e-15);
}

TEST(DynamicsTest, StateArrayRoundTripInPaperOrder) {
  AgentState s;
  s.p_W = {1, 2, 3};
  s.v_W = {4, 5, 6};
  s.q_WB = QuatFromYaw(0.7);
  s.omega_B = {0, 0, 0.3};
  s.pan = 0.1;
  s.tilt = -0.2;
  s.zoom = 2.5;
  const auto a = s.ToArray();
  EXPECT_EQ(a[kStatePos + 2], 3.0);
  EXPECT_EQ(a[kStateVel], 4.0);
  EXPECT_DOUBLE_EQ(a[kStateQuat], std::cos(0.35));       // w first
  EXPECT_DOUBLE_EQ(a[kStateQuat + 3], std::sin(0.35));   // z last
  EXPECT_EQ(a[kStateOmega + 2], 0.3);
  EXPECT_EQ(a[kStatePan], 0.1);
  EXPECT_EQ(a[kStateTilt], -0.2);
  EXPECT_EQ(a[kStateZoom], 2.5);
  EXPECT_EQ(AgentState::FromArray(a).ToArray(), a);
}

TEST(DynamicsTest, RandomizationNominalAtLevelZeroAndWithinRangeAtOne) {
  const AgentConfig cfg;
  const DynamicsParams nominal = NominalDynamicsParams(cfg);
  Rng rng(7);
  const DynamicsParams p0 = SampleDynamicsParams(cfg, 0.0, rng);
  EXPECT_DOUBLE_EQ(p0.time_constant, nominal.time_constant);
  EXPECT_DOUBLE_EQ(p0.accel_limit, nominal.accel_limit);
  EXPECT_EQ(p0.action_scale, nominal.action_scale);
  const RandomizationConfig& r = cfg.randomization;
  double tc_min = 1e9, tc_max = 0;
  for (int i = 0; i < 2000; ++i) {
    const DynamicsParams p = SampleDynamicsParams(cfg, 1.0, rng);
    const double f = p.time_constant / nominal.time_constant;
    EXPECT_GE(f, r.time_constant_scale_min);
    EXPECT_LE(f, r.time_constant_scale_max);
    tc_min = std::min(tc_min, f);
    tc_max = std::max(tc_max, f);
    const double g = p.accel_limit / nominal.accel_limit;
    EXPECT_GE(g, r.accel_limit_scale_min);
    EXPECT_LE(g, r.accel_limit_scale_max);
    for (std::size_t j = 0; j < kActionDim; ++j) {
      const double h = p.action_scale[j] / nominal.action_scale[j];
      EXPECT_GE(h, r.action_scale_min);
      EXPECT_LE(h, r.action_scale_max);
    }
  }
  // Uniform draws cover the range: the extremes of 2000 draws are within 1% of the bounds.
  const double width = r.time_constant_scale_max - r.time_constant_scale_min;
  EXPECT_LT(tc_min - r.time_constant_scale_min, 0.01 * width);
  EXPECT_LT(r.time_constant_scale_max - tc_max, 0.01 * width);
}

}  // namespace
}  // namespace datri::agents
