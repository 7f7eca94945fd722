// The reward's image term (paper eq. 16) against a hand computation, at box areas on both sides
// of the reference area and at boxes away from the image centre of a non-square image.
//
// What it catches: the size term normalised by A instead of A_ref (equal only at A = A_ref, where
// the term is 1 either way), the box side used instead of its area, the image width used for
// the vertical coordinate, the centre distance squared or taken per axis, and an image term
// granted without a held detection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "agents/core/reward.h"

namespace datri::agents {
namespace {

RewardConfig ImageConfig() {
  RewardConfig c;
  c.s_ctr = 0.3;
  c.lambda_ctr = 1.7;
  c.s_sz = 0.25;
  c.lambda_sz = 0.8;
  c.box_ref_px = 20.0;
  return c;
}

AgentView ViewWithBox(double u, double v, double box_px) {
  AgentView view;
  view.ego.has_data = true;
  view.ego.record.det_valid = 1.0;
  view.ego.record.u = u;
  view.ego.record.v = v;
  view.ego.record.box_px = box_px;
  return view;
}

TEST(Reward, ImageTermMatchesHandComputationAwayFromTheReferenceArea) {
  const RewardConfig c = ImageConfig();
  CameraConfig camera;
  camera.width_px = 1000;
  camera.height_px = 600;
  const Action zero{};
  const double a_ref = 20.0 * 20.0;
  struct Pixel {
    double u, v;
  };
  for (const Pixel px : {Pixel{500, 300}, Pixel{750, 150}, Pixel{120, 540}}) {
    for (double box : {5.0, 10.0, 20.0, 31.0, 60.0}) {
      // Normalised centre: u over the width, v over the height, origin at the image centre.
      const double cu = (px.u - 500.0) / 500.0;
      const double cv = (px.v - 300.0) / 300.0;
      const double area = box * box;
      const double expected = 0.3 * std::exp(-1.7 * std::sqrt(cu * cu + cv * cv)) +
                              0.25 * std::exp(-0.8 * std::abs(area - a_ref) / a_ref);
      const RewardTerms r =
          ComputeReward(ViewWithBox(px.u, px.v, box), 0, zero, zero, c, camera, 1.0 / 30, 1.0);
      EXPECT_NEAR(r.img, expected, 1e-12) << "u " << px.u << " v " << px.v << " box " << box;
      EXPECT_EQ(r.tri, 0.0);  // no triangulation in the view
    }
  }
}

TEST(Reward, NoImageTermWithoutAHeldDetection) {
  const RewardConfig c = ImageConfig();
  const CameraConfig camera;
  const Action zero{};
  AgentView view = ViewWithBox(640, 360, 20);
  view.ego.record.det_valid = 0.0;
  EXPECT_EQ(ComputeReward(view, 0, zero, zero, c, camera, 1.0 / 30, 1.0).img, 0.0);
  view = ViewWithBox(640, 360, 20);
  view.ego.has_data = false;
  EXPECT_EQ(ComputeReward(view, 0, zero, zero, c, camera, 1.0 / 30, 1.0).img, 0.0);
}

// r_tri = w_tri s_tri / max(sqrt(tr Sigma), floor)^p by hand, above and below the floor: p = 1 is
// eq. 15 exactly (bit for bit), p = 2 and 0.5 scale with the power of sigma, not of the reward.
TEST(Reward, TriangulationTermFollowsItsPrecisionExponent) {
  RewardConfig c;
  c.s_tri = 0.4;
  c.tri_floor_m = 0.5;
  CameraConfig camera;
  const Action zero{};
  AgentView view;
  view.tri.valid = true;
  for (double sigma : {0.2, 0.5, 1.5, 3.0}) {
    view.tri.sqrt_trace = sigma;
    const double s = std::max(sigma, 0.5);
    c.tri_exponent = 1.0;
    EXPECT_EQ(ComputeReward(view, 0, zero, zero, c, camera, 1.0 / 30, 0.8).tri, 0.8 * 0.4 / s);
    c.tri_exponent = 2.0;
    EXPECT_NEAR(ComputeReward(view, 0, zero, zero, c, camera, 1.0 / 30, 0.8).tri,
                0.8 * 0.4 / (s * s), 1e-14) << "sigma " << sigma;
    c.tri_exponent = 0.5;
    EXPECT_NEAR(ComputeReward(view, 0, zero, zero, c, camera, 1.0 / 30, 0.8).tri,
                0.8 * 0.4 / std::sqrt(s), 1e-14) << "sigma " << sigma;
  }
  view.tri.valid = false;
  c.tri_exponent = 2.0;
  EXPECT_EQ(ComputeReward(view, 0, zero, zero, c, camera, 1.0 / 30, 0.8).tri, 0.0);
}

}  // namespace
}  // namespace datri::agents
