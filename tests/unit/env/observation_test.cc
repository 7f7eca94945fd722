#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

#include "agents/core/camera.h"
#include "agents/core/detection.h"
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

// A held record of a noise-free detection of p_WT by an agent at p_W looking along yaw, with the
// target placed at (x, y) in normalised image coordinates (OpenCV axes) and at depth z.
HeldRecord RecordSeeing(const Eigen::Vector3d& p_W, double yaw, double pan, double tilt,
                        double x, double y, double z, const AgentConfig& agent,
                        Eigen::Vector3d* p_WT) {
  AgentState s;
  s.p_W = p_W;
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  s.pan = pan;
  s.tilt = tilt;
  s.zoom = 1.0;  // 60 deg across: |x| < 0.577, |y| < 0.325
  const CameraPose pose = CameraPoseFromState(s);
  *p_WT = pose.p_WC + pose.R_WC * Eigen::Vector3d(x * z, y * z, z);
  const Detection det = Detect(pose, IntrinsicsAtZoom(agent.camera, s.zoom), *p_WT, agent.camera,
                               agent.detection, DetectionDraws{}, 0.0);
  EXPECT_TRUE(det.valid) << "the test's target must be in view";
  HeldRecord h;
  h.record = MakeRecord(s, det);
  h.has_data = true;
  return h;
}

// Against the point the detection was made from: the box side fixes the depth along the optical
// axis, so the estimate is exact off the image centre too (scaling the unit ray by that depth
// would put this one, 0.4 and 0.25 off-axis, 9.6 % short).
TEST(Observation, MonocularEstimateRecoversTheDetectedPoint) {
  AgentConfig agent;
  Eigen::Vector3d p_WT, p;
  const HeldRecord h = RecordSeeing({5, -8, 20}, 0.7, 0.3, 0.2, 0.4, -0.25, 35.0, agent, &p_WT);
  ASSERT_TRUE(MonocularEstimate(h, agent, &p));
  EXPECT_LT((p - p_WT).norm(), 1e-9 * p_WT.norm());
  HeldRecord none = h;
  none.record.det_valid = 0.0;
  EXPECT_FALSE(MonocularEstimate(none, agent, &p));
  none = h;
  none.has_data = false;
  EXPECT_FALSE(MonocularEstimate(none, agent, &p));
}

// Without a triangulation the block is zeros, or with the fallback the mean of the monocular
// estimates (here only the teammate's: the agent's own detection is missed) flagged 0.
TEST(Observation, MonocularFallbackFillsTheTriangulationBlock) {
  AgentConfig agent;
  Eigen::Vector3d p_WT, unused;
  AgentView v;
  v.num_agents = 2;
  v.ego = RecordSeeing({0, 0, 15}, 0.0, 0.0, 0.1, -0.1, 0.05, 40.0, agent, &unused);
  v.ego.record.det_valid = 0.0;
  v.mates[0] = RecordSeeing({30, 10, 25}, 2.0, -0.2, 0.0, 0.2, 0.1, 50.0, agent, &p_WT);
  ASSERT_FALSE(v.tri.valid);
  ObservationConfig oc;
  RewardConfig rc;
  std::vector<float> o(FrameDim(2, oc));
  EncodeFrame(v, agent, oc, rc, o.data());
  for (int k = 32; k < 37; ++k) EXPECT_EQ(o[k], 0.0f) << k;
  oc.monocular_fallback = true;
  EncodeFrame(v, agent, oc, rc, o.data());
  EXPECT_EQ(o[32], 0.0f);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(o[33 + k], (p_WT[k] - v.ego.record.p_W[k]) / 100.0, 1e-6);
  EXPECT_EQ(o[36], 1.0f);
  // Two detections of the same point average to it; none leaves the block at zeros.
  Eigen::Vector3d p_own, p;
  v.ego = RecordSeeing({0, 0, 15}, 0.0, 0.0, 0.1, -0.1, 0.05, 40.0, agent, &p_own);
  v.mates[0] = RecordSeeing({30, 10, 25}, 2.0, -0.2, 0.0, 0.2, 0.1, 50.0, agent, &p_WT);
  ASSERT_FALSE(v.tri.valid);  // so the estimate below is the monocular mean
  ASSERT_TRUE(BestTargetEstimate(v, agent, &p));
  EXPECT_LT((p - 0.5 * (p_own + p_WT)).norm(), 1e-9 * p.norm());
  v.ego.record.det_valid = v.mates[0].record.det_valid = 0.0;
  EXPECT_FALSE(BestTargetEstimate(v, agent, &p));
  EncodeFrame(v, agent, oc, rc, o.data());
  for (int k = 32; k < 37; ++k) EXPECT_EQ(o[k], 0.0f) << k;
}

TEST(Observation, PolicyLayoutMismatchNamesTheBlock) {
  ObservationConfig oc;
  std::vector<PolicyObsField> recorded;
  for (const auto& b : ObservationLayout(2, oc)) recorded.push_back({b.name, b.dim});
  EXPECT_EQ(PolicyLayoutMismatch(recorded, ObservationLayout(2, oc)), "");
  EXPECT_EQ(PolicyLayoutMismatch({}, ObservationLayout(2, oc)), "");  // none recorded
  oc.monocular_fallback = true;
  EXPECT_EQ(PolicyLayoutMismatch(recorded, ObservationLayout(2, oc)),
            "observation block 3 is triangulation[5] in the policy file, "
            "triangulation_or_monocular[5] in this configuration");
  oc.monocular_fallback = false;
  oc.stack_k = 2;
  oc.stack_skip = 10;
  const auto stacked = ObservationLayout(2, oc);
  ASSERT_EQ(stacked.size(), 2 * recorded.size());
  EXPECT_EQ(stacked[recorded.size()].name, "ego_state@t-10");
  EXPECT_NE(PolicyLayoutMismatch(recorded, stacked).find("block 0 is ego_state[12]"),
            std::string::npos);
}

// An optional block of `width` values inserted before the previous action: everything else of
// `with` is `plain`'s, in order. Returns where the block starts.
std::size_t ExpectBlockBeforePreviousAction(const std::vector<float>& with,
                                            const std::vector<float>& plain, std::size_t width) {
  EXPECT_EQ(with.size(), plain.size() + width);
  const std::size_t at = plain.size() - kActionDim;
  for (std::size_t k = 0; k < at; ++k) EXPECT_EQ(with[k], plain[k]) << k;
  for (std::size_t k = 0; k < kActionDim; ++k) EXPECT_EQ(with[at + width + k], plain[at + k]) << k;
  return at;
}

TEST(Observation, TrackBlockEncodesTheHandComputedValues) {
  AgentView v = HandView();
  AgentConfig agent;
  ObservationConfig oc;
  RewardConfig rc;
  std::vector<float> plain(static_cast<std::size_t>(FrameDim(2, oc)));
  EncodeFrame(v, agent, oc, rc, plain.data());
  oc.use_track = true;
  ASSERT_EQ(FrameDim(2, oc), 53);
  const auto layout = FrameLayout(2, oc);
  ASSERT_EQ(layout[layout.size() - 2].name, "track");
  std::vector<float> o(static_cast<std::size_t>(FrameDim(2, oc)));
  // Without a track: nine zeros between the triangulation and the previous action, the rest as
  // without the switch.
  EncodeFrame(v, agent, oc, rc, o.data());
  const std::size_t at = ExpectBlockBeforePreviousAction(o, plain, 9);
  for (std::size_t k = 0; k < 9; ++k) EXPECT_EQ(o[at + k], 0.0f) << k;
  // A track 50 m east of the ego record at (10, -20, 30), moving (3, -6, 1) m/s, sigma 10 m,
  // its newest record 0.25 s old.
  v.track.valid = true;
  v.track.p_W = {60, -20, 40};
  v.track.v_W = {3, -6, 1};
  v.track.sigma_m = 10.0;
  v.track.age_s = 0.25;
  EncodeFrame(v, agent, oc, rc, o.data());
  const float want[9] = {1.0f, 0.5f, 0.0f, 0.1f, 0.5f, -1.0f, 0.5f, 0.5f, 0.5f};
  for (std::size_t k = 0; k < 9; ++k) EXPECT_NEAR(o[at + k], want[k], 1e-6) << k;
  // The age is clipped like the AoI.
  v.track.age_s = 100.0;
  EncodeFrame(v, agent, oc, rc, o.data());
  EXPECT_FLOAT_EQ(o[at + 8], static_cast<float>(oc.aoi_clip));
}

// The nearest held teammate, by hand: of a teammate 50 m east and one 12 m north moving
// (0, 2, 1) m/s, the second, with the ego's (3, 0, 0) m/s taken off; without that record the
// first, its distance clipped at the scale; with no teammate held, zeros.
TEST(Observation, NearestMateBlockEncodesTheHandComputedValues) {
  AgentView v = HandView();
  v.num_agents = 3;
  v.mates[1].has_data = true;
  v.mates[1].record.p_W[0] = 10;
  v.mates[1].record.p_W[1] = -8;
  v.mates[1].record.p_W[2] = 30;
  v.mates[1].record.v_W[1] = 2;
  v.mates[1].record.v_W[2] = 1;
  AgentConfig agent;
  ObservationConfig oc;
  RewardConfig rc;
  std::vector<float> plain(static_cast<std::size_t>(FrameDim(3, oc)));
  EncodeFrame(v, agent, oc, rc, plain.data());
  oc.nearest_mate = true;
  ASSERT_EQ(FrameDim(3, oc), FrameDim(3, ObservationConfig{}) + 8);
  const auto layout = FrameLayout(3, oc);
  ASSERT_EQ(layout[layout.size() - 2].name, "nearest_mate");
  std::vector<float> o(static_cast<std::size_t>(FrameDim(3, oc)));
  EncodeFrame(v, agent, oc, rc, o.data());
  const std::size_t at = ExpectBlockBeforePreviousAction(o, plain, 8);
  const DynamicsConfig& d = agent.dynamics;
  const double want[8] = {1, 0, 1, 0, 12.0 / 20.0, -3.0 / d.vel_xy_scale, 2.0 / d.vel_xy_scale,
                          1.0 / d.vel_z_scale};
  for (std::size_t k = 0; k < 8; ++k) EXPECT_NEAR(o[at + k], want[k], 1e-6) << k;
  v.mates[1].has_data = false;
  EncodeFrame(v, agent, oc, rc, o.data());
  const double far[8] = {1, 1, 0, 0, 1, -3.0 / d.vel_xy_scale, 0, 0};
  for (std::size_t k = 0; k < 8; ++k) EXPECT_NEAR(o[at + k], far[k], 1e-6) << k;
  v.mates[0].has_data = false;
  EncodeFrame(v, agent, oc, rc, o.data());
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(o[at + k], 0.0f) << k;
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
  // The table lists every block, the optional track and nearest-mate blocks included.
  ObservationConfig with_track;
  with_track.use_track = true;
  with_track.nearest_mate = true;
  const auto layout = FrameLayout(2, with_track);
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
