#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "agents/core/base/rng.h"
#include "agents/core/camera.h"
#include "agents/core/frames.h"

namespace datri::agents {
namespace {

TEST(FramesTest, RWCIsProperRotation) {
  Rng rng(3);
  for (int i = 0; i < 200; ++i) {
    const double yaw = rng.Uniform(-3.2, 3.2);
    const double pan = rng.Uniform(-3.0, 3.0);
    const double tilt = rng.Uniform(-1.6, 1.1);
    const Eigen::Matrix3d r = RWCFromYawPanTilt(yaw, pan, tilt);
    EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  }
}

// Hand computation: at zero yaw/pan/tilt the camera z axis is body x = world east, camera x
// (image right) is body -y (east-facing: right is south), camera y (image down) is world down.
TEST(FramesTest, CameraLooksAlongBodyXAtZeroGimbal) {
  const Eigen::Matrix3d r = RWCFromYawPanTilt(0, 0, 0);
  EXPECT_NEAR((r.col(2) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.col(0) - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((r.col(1) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-15);
  // Yaw 90 deg: body x points north, so does the optical axis.
  const Eigen::Matrix3d r90 = RWCFromYawPanTilt(std::numbers::pi / 2, 0, 0);
  EXPECT_NEAR((r90.col(2) - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-15);
}

TEST(FramesTest, PanAndTiltSigns) {
  const double a = 0.4;
  // Positive pan turns the optical axis left (towards +y body, CCW from above).
  const Eigen::Vector3d z_pan = RWCFromYawPanTilt(0, a, 0).col(2);
  EXPECT_NEAR((z_pan - Eigen::Vector3d(std::cos(a), std::sin(a), 0)).norm(), 0.0, 1e-15);
  // Positive tilt raises it.
  const Eigen::Vector3d z_tilt = RWCFromYawPanTilt(0, 0, a).col(2);
  EXPECT_NEAR((z_tilt - Eigen::Vector3d(std::cos(a), 0, std::sin(a))).norm(), 0.0, 1e-15);
  // Tilt -90 deg looks straight down; image "up" (-y_C) then points forward (body x).
  const Eigen::Matrix3d down = RWCFromYawPanTilt(0, 0, -std::numbers::pi / 2);
  EXPECT_NEAR((down.col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((-down.col(1) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-15);
}

TEST(FramesTest, QuaternionYawRoundTripMatchesRotation) {
  Rng rng(5);
  for (int i = 0; i < 100; ++i) {
    const double yaw = rng.Uniform(-3.1, 3.1);
    const Eigen::Quaterniond q = QuatFromYaw(yaw);
    EXPECT_NEAR(YawFromQuat(q), yaw, 1e-12);
    EXPECT_NEAR((q.toRotationMatrix() - RWBFromYaw(yaw)).norm(), 0.0, 1e-12);
  }
}

TEST(CameraTest, IntrinsicsFromZoom) {
  const CameraConfig cfg;
  const Intrinsics k1 = IntrinsicsAtZoom(cfg, 1.0);
  EXPECT_NEAR(k1.fx, 640.0 / std::tan(std::numbers::pi / 6), 1e-9);
  EXPECT_NEAR(k1.fx, 1108.5, 0.1);
  EXPECT_EQ(k1.fy, k1.fx);
  EXPECT_EQ(k1.cx, 640.0);
  EXPECT_EQ(k1.cy, 360.0);
  const Intrinsics k5 = IntrinsicsAtZoom(cfg, 5.0);
  EXPECT_NEAR(k5.fx, 5.0 * k1.fx, 1e-9);
  EXPECT_EQ(k5.cx, 640.0);
}

TEST(CameraTest, ProjectMatchesOpenCvProjectPoints) {
  Rng rng(11);
  CameraConfig cfg;
  cfg.cx_px = 633.0;
  cfg.cy_px = 371.0;
  for (int trial = 0; trial < 20; ++trial) {
    AgentState s;
    s.p_W = {rng.Uniform(-50, 50), rng.Uniform(-50, 50), rng.Uniform(5, 100)};
    s.q_WB = QuatFromYaw(rng.Uniform(-3, 3));
    s.pan = rng.Uniform(-2.9, 2.9);
    s.tilt = rng.Uniform(-1.5, 1.0);
    s.zoom = rng.Uniform(1, 10);
    const CameraPose pose = CameraPoseFromState(s);
    const Intrinsics intr = IntrinsicsAtZoom(cfg, s.zoom);
    // OpenCV: x_C = R_CW p_W + t, t = -R_CW p_WC.
    const Eigen::Matrix3d R_CW = pose.R_WC.transpose();
    const Eigen::Vector3d t = -R_CW * pose.p_WC;
    cv::Mat R(3, 3, CV_64F), rvec, tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R.at<double>(i, j) = R_CW(i, j);
    cv::Rodrigues(R, rvec);
    cv::Mat K = (cv::Mat_<double>(3, 3) << intr.fx, 0, intr.cx, 0, intr.fy, intr.cy, 0, 0, 1);
    std::vector<cv::Point3d> pts;
    std::vector<Eigen::Vector3d> eig;
    while (pts.size() < 50) {
      // Points in front of the camera at 5..300 m.
      const Eigen::Vector3d d_C(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 1.0);
      const Eigen::Vector3d p_W = pose.p_WC + pose.R_WC * (d_C * rng.Uniform(5, 300));
      pts.emplace_back(p_W.x(), p_W.y(), p_W.z());
      eig.push_back(p_W);
    }
    std::vector<cv::Point2d> uv_cv;
    cv::projectPoints(pts, rvec, tvec, K, cv::noArray(), uv_cv);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Projection p = Project(pose, intr, eig[i]);
      ASSERT_TRUE(p.in_front);
      EXPECT_NEAR(p.uv.x(), uv_cv[i].x, 1e-6);
      EXPECT_NEAR(p.uv.y(), uv_cv[i].y, 1e-6);
    }
  }
}

TEST(CameraTest, ProjectUnprojectIdentity) {
  Rng rng(13);
  const CameraConfig cfg;
  for (int i = 0; i < 500; ++i) {
    AgentState s;
    s.p_W = {rng.Uniform(-50, 50), rng.Uniform(-50, 50), rng.Uniform(5, 100)};
    s.q_WB = QuatFromYaw(rng.Uniform(-3, 3));
    s.pan = rng.Uniform(-2.9, 2.9);
    s.tilt = rng.Uniform(-1.5, 1.0);
    s.zoom = rng.Uniform(1, 10);
    const CameraPose pose = CameraPoseFromState(s);
    const Intrinsics intr = IntrinsicsAtZoom(cfg, s.zoom);
    // pixel -> ray -> point at a random distance -> pixel.
    const Eigen::Vector2d uv(rng.Uniform(0, 1280), rng.Uniform(0, 720));
    const Eigen::Vector3d ray = Unproject(pose, intr, uv);
    EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
    const Projection p = Project(pose, intr, pose.p_WC + rng.Uniform(1, 400) * ray);
    ASSERT_TRUE(p.in_front);
    EXPECT_NEAR((p.uv - uv).norm(), 0.0, 1e-7);
    // point -> pixel -> ray is the direction to the point.
    const Eigen::Vector3d q = pose.p_WC + pose.R_WC * Eigen::Vector3d(rng.Uniform(-0.5, 0.5),
                                                                      rng.Uniform(-0.3, 0.3), 1.0) *
                                              rng.Uniform(2, 300);
    const Eigen::Vector3d dir = (q - pose.p_WC).normalized();
    EXPECT_NEAR((Unproject(pose, intr, Project(pose, intr, q).uv) - dir).norm(), 0.0, 1e-12);
  }
}

TEST(CameraTest, BehindCameraIsNotInFront) {
  const CameraPose pose = CameraPoseFromState(AgentState{});  // looking east
  const Intrinsics intr = IntrinsicsAtZoom(CameraConfig{}, 1.0);
  EXPECT_FALSE(Project(pose, intr, Eigen::Vector3d(-10, 0, 0)).in_front);
  EXPECT_TRUE(Project(pose, intr, Eigen::Vector3d(10, 0, 0)).in_front);
  EXPECT_NEAR(Project(pose, intr, Eigen::Vector3d(10, 0, 0)).depth, 10.0, 1e-12);
}

// A point at horizontal angle theta from the optical axis (left of it) is inside the image iff
// tan(theta) <= tan(hfov/2) / zoom.
TEST(CameraTest, FovEdgesAtZoomOneAndFive) {
  const CameraConfig cfg;
  AgentState s;
  const CameraPose pose = CameraPoseFromState(s);  // optical axis east, image left = north
  for (double zoom : {1.0, 5.0}) {
    const Intrinsics intr = IntrinsicsAtZoom(cfg, zoom);
    const double half = std::atan(std::tan(DegToRad(30.0)) / zoom);
    for (double sign : {-1.0, 1.0}) {
      for (double delta : {-1e-4, 1e-4}) {
        const double th = half + delta;
        const Eigen::Vector3d p(100 * std::cos(th), sign * 100 * std::sin(th), 0.0);
        const Projection pr = Project(pose, intr, p);
        ASSERT_TRUE(pr.in_front);
        EXPECT_EQ(InFov(pr.uv, cfg), delta < 0) << "zoom " << zoom << " sign " << sign;
      }
    }
  }
}

TEST(CameraTest, BoxSideHandComputation) {
  const Intrinsics k1 = IntrinsicsAtZoom(CameraConfig{}, 1.0);
  // 0.5 m at 100 m, f = 1108.55 px: 5.5426 px.
  EXPECT_NEAR(BoxSidePx(k1, 100.0, 0.5), 1108.5125168 * 0.5 / 100.0, 1e-6);
  const Intrinsics k4 = IntrinsicsAtZoom(CameraConfig{}, 4.0);
  EXPECT_NEAR(BoxSidePx(k4, 200.0, 0.5), 4 * 1108.5125168 * 0.005 / 2, 1e-6);
  EXPECT_EQ(BoxSidePx(k1, -1.0, 0.5), 0.0);
}

}  // namespace
}  // namespace datri::agents
