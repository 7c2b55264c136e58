#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/camera_model.h"
#include "core/pose.h"
#include "core/so3.h"
#include "frontend/gyro_rotation_integrator.h"
#include "frontend/rotation_prediction.h"
#include "support/synthetic_image.h"

using namespace skidvio;
using namespace skidvio::test;

namespace {

constexpr double kDeg = M_PI / 180.0;

std::shared_ptr<const CameraModel> distortedCamera(DistortionModel model) {
  CameraIntrinsics k;
  k.distortion = model;
  k.fx = 410.0;
  k.fy = 405.0;
  k.cx = 322.0;
  k.cy = 197.0;
  k.width = 640;
  k.height = 400;
  k.distortion_coeffs = model == DistortionModel::kRadtan ? std::vector<double>{-0.28, 0.07, 0.0004, -0.0002}
                                                           : std::vector<double>{-0.01, 0.02, -0.005, 0.001};
  return makeCamera(k);
}

}  // namespace

TEST_CASE("predictRotatedPixels: a roll about the optical axis turns the image about the principal point",
          "[frontend][rotation]") {
  // The synthetic views: rolling the camera by angle a shows the texture
  // point of pixel u0 at u1 = R(-a) (u0 - c) + c (mapBetweenViews), which is
  // a rotation of the camera frame by -a about its z axis.
  const double a = 7.0 * kDeg;
  const cv::Matx23d M0 = viewMap(0.0, {0.0, 0.0}, syntheticPrincipalPoint());
  const cv::Matx23d M1 = viewMap(a, {0.0, 0.0}, syntheticPrincipalPoint());
  const Mat3 R_C1_C0 = Exp(Vec3(0.0, 0.0, -a));
  const std::vector<cv::Point2f> uv0 = {{319.5f, 199.5f}, {10.0f, 12.0f}, {630.0f, 390.0f}, {100.0f, 300.0f}};
  const std::vector<cv::Point2f> uv1 = predictRotatedPixels(*syntheticCamera(), R_C1_C0, uv0);
  REQUIRE(uv1.size() == uv0.size());
  for (std::size_t i = 0; i < uv0.size(); ++i) {
    const cv::Point2d expected = mapBetweenViews(M0, M1, cv::Point2d(uv0[i]));
    INFO("point " << i);
    CHECK(uv1[i].x == Approx(expected.x).margin(1e-3));
    CHECK(uv1[i].y == Approx(expected.y).margin(1e-3));
  }
  // The principal point stays, the corners move by ~r * a.
  CHECK(std::hypot(uv1[2].x - uv0[2].x, uv1[2].y - uv0[2].y) > 40.0);
}

TEST_CASE("predictRotatedPixels: distorted cameras re-project a point at infinity", "[frontend][rotation]") {
  for (const DistortionModel model : {DistortionModel::kRadtan, DistortionModel::kEquidistant}) {
    const std::shared_ptr<const CameraModel> camera = distortedCamera(model);
    const Mat3 R_C1_C0 = Exp(Vec3(0.02, -0.06, 0.01));  // mostly a pan (yaw about the camera's y axis)
    std::vector<cv::Point2f> uv0;
    std::vector<Vec2> expected;
    for (double x = -0.5; x <= 0.5; x += 0.25) {
      for (double y = -0.3; y <= 0.3; y += 0.3) {
        const Vec3 p_C0(x, y, 1.0);  // a direction: depth does not matter for a pure rotation
        const std::optional<Vec2> u0 = camera->project(p_C0);
        const std::optional<Vec2> u1 = camera->project(R_C1_C0 * p_C0);
        REQUIRE(u0);
        REQUIRE(u1);
        uv0.emplace_back(static_cast<float>(u0->x()), static_cast<float>(u0->y()));
        expected.push_back(*u1);
      }
    }
    const std::vector<cv::Point2f> uv1 = predictRotatedPixels(*camera, R_C1_C0, uv0);
    for (std::size_t i = 0; i < uv0.size(); ++i) {
      INFO("model " << static_cast<int>(model) << ", point " << i);
      CHECK(std::hypot(uv1[i].x - expected[i].x(), uv1[i].y - expected[i].y()) < 1e-3);
    }
  }
}

TEST_CASE("predictRotatedPixels: a ray turned behind the camera keeps its pixel", "[frontend][rotation]") {
  const std::vector<cv::Point2f> uv0 = {{100.0f, 100.0f}, {500.0f, 300.0f}};
  const std::vector<cv::Point2f> uv1 = predictRotatedPixels(*syntheticCamera(), Exp(Vec3(0.0, M_PI, 0.0)), uv0);
  REQUIRE(uv1.size() == 2);
  CHECK(uv1[0] == uv0[0]);
  CHECK(uv1[1] == uv0[1]);
  // The identity predicts no motion.
  const std::vector<cv::Point2f> same = predictRotatedPixels(*syntheticCamera(), Mat3::Identity(), uv0);
  CHECK(std::hypot(same[1].x - uv0[1].x, same[1].y - uv0[1].y) < 1e-4);
}

TEST_CASE("GyroRotationIntegrator: a constant rate between two image times", "[frontend][rotation]") {
  const Vec3 w_I(0.1, -0.3, 0.8);   // rad/s
  const Vec3 b_g(0.01, 0.02, -0.03);
  GyroRotationIntegrator gyro;
  const TimeNs dt = 5'000'000;  // 200 Hz
  // Samples from 0; the interval starts between two of them and ends
  // between two others, past the last one (the held rate fills the rest).
  const TimeNs t0 = 12'300'000, t1 = 112'300'000;
  bool restarted = false;
  for (TimeNs t = 0; t <= 110'000'000; t += dt) {
    if (!restarted && t > t0) {
      gyro.restart(t0);
      restarted = true;
    }
    gyro.add(ImuSample{t, w_I + b_g, Vec3::Zero()}, b_g);
  }
  REQUIRE(gyro.started());
  const Mat3 expected = Exp(w_I * toSeconds(t1 - t0));
  CHECK((gyro.rotationAt(t1) - expected).norm() < 1e-12);
  // Without the bias correction the rotation would be off by |b_g| * 0.1 s.
  CHECK((Exp((w_I + b_g) * toSeconds(t1 - t0)) - expected).norm() > 1e-3);
  // A restart forgets the rotation.
  gyro.restart(t1);
  CHECK((gyro.rotationAt(t1) - Mat3::Identity()).norm() < 1e-15);
  gyro.add(ImuSample{115'000'000, w_I + b_g, Vec3::Zero()}, b_g);
  CHECK((gyro.rotationAt(120'000'000) - Exp(w_I * toSeconds(120'000'000 - t1))).norm() < 1e-12);
}

TEST_CASE("GyroRotationIntegrator: a rate growing linearly about a fixed axis", "[frontend][rotation]") {
  // w(t) = axis * (c0 + c1 t): the angle is its integral, which the mean of
  // two rates integrates exactly.
  const Vec3 axis = Vec3(0.3, -0.2, 0.9).normalized();
  const double c0 = 0.2, c1 = 3.0;  // rad/s, rad/s^2
  GyroRotationIntegrator gyro;
  gyro.restart(0);
  for (TimeNs t = 0; t <= 100'000'000; t += 5'000'000)
    gyro.add(ImuSample{t, axis * (c0 + c1 * toSeconds(t)), Vec3::Zero()}, Vec3::Zero());
  const double T = 0.1;
  const Mat3 expected = Exp(axis * (c0 * T + 0.5 * c1 * T * T));
  CHECK((gyro.rotationAt(100'000'000) - expected).norm() < 1e-12);
  // An old sample is ignored.
  gyro.add(ImuSample{50'000'000, Vec3(5.0, 5.0, 5.0), Vec3::Zero()}, Vec3::Zero());
  CHECK((gyro.rotationAt(100'000'000) - expected).norm() < 1e-12);
}

TEST_CASE("cameraRotationFromImu: the camera rotation of two IMU poses", "[frontend][rotation]") {
  const Pose T_I_C{Exp(Vec3(-1.2, 0.05, -1.5)), Vec3(0.1, 0.0, 0.05)};
  const Pose T_G_I0{Exp(Vec3(0.02, -0.01, 0.4)), Vec3(1.0, 2.0, 0.0)};
  const Pose T_G_I1{Exp(Vec3(0.03, 0.01, 0.47)), Vec3(1.2, 2.05, 0.01)};
  const Mat3 R_I0_I1 = T_G_I0.R.transpose() * T_G_I1.R;
  const Mat3 R_G_C0 = (T_G_I0 * T_I_C).R, R_G_C1 = (T_G_I1 * T_I_C).R;
  const Mat3 R_C1_C0 = R_G_C1.transpose() * R_G_C0;
  CHECK((cameraRotationFromImu(R_I0_I1, T_I_C.R) - R_C1_C0).norm() < 1e-12);
}
