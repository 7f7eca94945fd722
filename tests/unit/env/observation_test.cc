#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

#include "agents/core/observation.h"
#include "agents/core/reward.h"

namespace datri::agents {
namespace {

AgentView HandView() {
  AgentView v;
  v.self = 0;
  v.num_agents = 2;
  v.ego.has_data = true;
  AgentRecord& e = v.ego.record;
  e.p_W[0] = 10;
  e.p_W[1] = -20;
  e.p_W[2] = 30;
  e.v_W[0] = 3;
  e.yaw = std::numbers::pi / 2;
  e.pan = std::numbers::pi / 4;
  e.tilt = -std::numbers::pi / 4;
  e.zoom = 5.5;
  e.det_valid = 1;
  e.u = 960;  // three quarters of 1280
  e.v = 180;  // a quarter of 720
  e.box_px = 24;
  v.mates[0].has_data = true;
  v.mates[0].aoi_s = 0.25;
  v.mates[0].record.p_W[0] = 60;
  v.mates[0].record.p_W[1] = -20;
  v.mates[0].record.p_W[2] = 30;
  v.prev_action = {0.1, -0.2, 0.3, -0.4, 0.5, -0.6, 0.7};
  return v;
}

TEST(Observation, FrameLayoutMatchesThePaperScale) {
  ObservationConfig c;
  EXPECT_EQ(FrameDim(2, c), 44);
  c.use_aoi = false;
  EXPECT_EQ(FrameDim(2, c), 43);
  c.use_aoi = true;
  EXPECT_EQ(FrameDim(3, c), 60);
  c.stack_k = 4;
  EXPECT_EQ(ObservationDim(2, c), 176);
  int sum = 0;
  for (const auto& b : FrameLayout(4, c)) sum += b.dim;
  EXPECT_EQ(sum, FrameDim(4, c));
}

TEST(Observation, EncodesTheHandComputedValues) {
  const AgentView v = HandView();
  AgentConfig agent;
  ObservationConfig oc;
  RewardConfig rc;
  std::vector<float> o(FrameDim(2, oc));
  EncodeFrame(v, agent, oc, rc, o.data());
  EXPECT_FLOAT_EQ(o[0], 0.1f);   // 10 m / 100 m
  EXPECT_FLOAT_EQ(o[1], -0.2f);
  EXPECT_FLOAT_EQ(o[2], 0.3f);
  EXPECT_FLOAT_EQ(o[3], 0.5f);   // 3 m/s / 6 m/s
  EXPECT_NEAR(o[6], 0.0f, 1e-7); // cos(pi/2)
  EXPECT_FLOAT_EQ(o[7], 1.0f);   // sin(pi/2)
  EXPECT_FLOAT_EQ(o[9], 0.25f);  // pan / pi
  EXPECT_FLOAT_EQ(o[10], -0.5f); // tilt / (pi/2)
  EXPECT_FLOAT_EQ(o[11], 0.5f);  // (5.5 - 1) / 9
  EXPECT_FLOAT_EQ(o[12], 1.0f);  // detection valid
  EXPECT_FLOAT_EQ(o[13], 0.5f);  // u = 3/4 of the width
  EXPECT_FLOAT_EQ(o[14], -0.5f); // v = 1/4 of the height
  EXPECT_FLOAT_EQ(o[15], 0.0f);  // box at the reference size
  EXPECT_FLOAT_EQ(o[16], 0.5f);  // teammate 50 m east, relative
  EXPECT_FLOAT_EQ(o[17], 0.0f);
  EXPECT_FLOAT_EQ(o[31], 0.5f);  // AoI 0.25 s / 0.5 s
  EXPECT_FLOAT_EQ(o[32], 0.0f);  // no triangulation
  for (int k = 0; k < 7; ++k) EXPECT_FLOAT_EQ(o[37 + k], static_cast<float>(v.prev_action[k]));
}

TEST(Observation, FrameStackIsNewestFirstWithSkip) {
  FrameStack s(1, 3, 2);  // frames t, t-2, t-4
  float f = 0;
  s.Reset(&f);
  for (int k = 1; k <= 6; ++k) {
    f = static_cast<float>(k);
    s.Push(&f);
  }
  float out[3];
  s.Write(out);
  EXPECT_EQ(out[0], 6.0f);
  EXPECT_EQ(out[1], 4.0f);
  EXPECT_EQ(out[2], 2.0f);
}

// The table in trainer/README.md documents the layout; it must agree with the code.
TEST(Observation, DocumentedTableMatchesTheLayout) {
  std::ifstream f(std::string(DATRI_SOURCE_DIR) + "/trainer/README.md");
  ASSERT_TRUE(f) << "trainer/README.md missing";
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  // Rows look like: | `ego_state` | 12 | ...
  std::regex row(R"(\|\s*`([a-z_0-9]+)`\s*\|\s*(\d+)\s*\|)");
  std::vector<std::pair<std::string, int>> documented;
  for (std::sregex_iterator it(text.begin(), text.end(), row), end; it != end; ++it)
    documented.emplace_back((*it)[1], std::stoi((*it)[2]));
  const auto layout = FrameLayout(2, ObservationConfig{});
  ASSERT_EQ(documented.size(), layout.size());
  for (std::size_t k = 0; k < layout.size(); ++k) {
    EXPECT_EQ(documented[k].first, layout[k].name);
    EXPECT_EQ(documented[k].second, layout[k].dim);
  }
}

TEST(Reward, TermsMatchTheEquations) {
  AgentView v = HandView();
  v.tri.valid = true;
  v.tri.sqrt_trace = 2.0;
  RewardConfig c;
  CameraConfig cam;
  Action a{}, prev{};
  a[0] = 1.0;
  const RewardTerms r = ComputeReward(v, 1, a, prev, c, cam, 1.0 / 30.0, 0.5);
  EXPECT_DOUBLE_EQ(r.tri, 0.5 * c.s_tri / 2.0);
  // centre offset (0.5, -0.5): |c - c0| = sqrt(0.5); box exactly at the reference
  EXPECT_NEAR(r.img, c.s_ctr * std::exp(-c.lambda_ctr * std::sqrt(0.5)) + c.s_sz, 1e-12);
  EXPECT_DOUBLE_EQ(r.coll, -c.s_coll / 30.0);
  EXPECT_DOUBLE_EQ(r.act, -(c.w_action + c.w_jerk) / 7.0);
  v.tri.sqrt_trace = 1e-6;  // floored
  EXPECT_DOUBLE_EQ(ComputeReward(v, 0, a, prev, c, cam, 1.0 / 30.0, 1.0).tri,
                   c.s_tri / c.tri_floor_m);
  v.tri.valid = false;
  EXPECT_DOUBLE_EQ(ComputeReward(v, 0, a, prev, c, cam, 1.0 / 30.0, 1.0).tri, 0.0);
}

// HandView with a valid triangulated estimate at p_WT.
AgentView ViewWithEstimate(const Eigen::Vector3d& p_WT) {
  AgentView v = HandView();
  v.tri.valid = true;
  v.tri.sqrt_trace = 2.0;
  v.tri.p_WT = p_WT;
  return v;
}

// The standoff term by hand: the ego record is at (10, -20, 30); an estimate 3-4-0 from it is
// 5 m away, so with d_standoff 20 m the ramp is 1 - 5/20 = 0.75. It is off by default, zero
// beyond d_standoff and without an estimate.
TEST(Reward, StandoffRampsInBelowTheStandoffRange) {
  AgentView v = ViewWithEstimate(Eigen::Vector3d(13, -16, 30));
  RewardConfig c;
  CameraConfig cam;
  Action a{}, prev{};
  const double dt = 1.0 / 30.0;
  EXPECT_EQ(ComputeReward(v, 0, a, prev, c, cam, dt, 1.0).standoff, 0.0);
  c.s_standoff = 60.0;
  c.d_standoff_m = 20.0;
  const RewardTerms r = ComputeReward(v, 0, a, prev, c, cam, dt, 1.0);
  EXPECT_NEAR(r.standoff, -60.0 * dt * 0.75, 1e-12);
  EXPECT_NEAR(r.total(), r.tri + r.img + r.coll + r.act - 1.5, 1e-12);
  v.tri.p_WT = Eigen::Vector3d(10, 5, 30);  // 25 m away
  EXPECT_EQ(ComputeReward(v, 0, a, prev, c, cam, dt, 1.0).standoff, 0.0);
  v.tri.p_WT = Eigen::Vector3d(13, -16, 30);
  v.tri.valid = false;
  EXPECT_EQ(ComputeReward(v, 0, a, prev, c, cam, dt, 1.0).standoff, 0.0);
}

// The look-up term by hand from the same ego record (10, -20, 30): an estimate 3-4 across and
// 5 up is at 45 deg elevation, so with the limit at 30 deg the ramp is (45 - 30) / (90 - 30) =
// 0.25; straight overhead it is 1, level or below 0. Off by default and without an estimate.
TEST(Reward, ElevationRampsInAboveTheLookUpLimit) {
  AgentView v = ViewWithEstimate(Eigen::Vector3d(13, -16, 35));
  RewardConfig c;
  CameraConfig cam;
  Action a{}, prev{};
  const double dt = 1.0 / 30.0;
  EXPECT_EQ(ComputeReward(v, 0, a, prev, c, cam, dt, 1.0).elevation, 0.0);
  c.s_elevation = 12.0;
  c.elevation_limit_deg = 30.0;
  RewardTerms r = ComputeReward(v, 0, a, prev, c, cam, dt, 1.0);
  EXPECT_NEAR(r.elevation, -12.0 * dt * 0.25, 1e-12);
  EXPECT_EQ(r.standoff, 0.0);  // the standoff weight stays off
  EXPECT_NEAR(r.total(), r.tri + r.img + r.coll + r.act - 0.1, 1e-12);
  v.tri.p_WT = Eigen::Vector3d(10, -20, 80);  // overhead
  EXPECT_NEAR(ComputeReward(v, 0, a, prev, c, cam, dt, 1.0).elevation, -12.0 * dt, 1e-12);
  v.tri.p_WT = Eigen::Vector3d(13, -16, 30);  // level
  EXPECT_EQ(ComputeReward(v, 0, a, prev, c, cam, dt, 1.0).elevation, 0.0);
  v.tri.p_WT = Eigen::Vector3d(10, -20, 0);  // straight below
  EXPECT_EQ(ComputeReward(v, 0, a, prev, c, cam, dt, 1.0).elevation, 0.0);
  v.tri.p_WT = Eigen::Vector3d(10, -20, 80);
  v.tri.valid = false;
  EXPECT_EQ(ComputeReward(v, 0, a, prev, c, cam, dt, 1.0).elevation, 0.0);
}

}  // namespace
}  // namespace datri::agents
