#include <catch2/catch.hpp>

#include <opencv2/calib3d.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/equidistant_camera.h"
#include "core/pinhole_radtan_camera.h"
#include "support/numerical_jacobian.h"

using namespace skidvio;
using skidvio::test::numericalJacobian;
using skidvio::test::requireJacobianNear;

namespace {

CameraIntrinsics intrinsics(DistortionModel model, double fx, double fy, double cx, double cy, int w, int h,
                            std::vector<double> coeffs) {
  CameraIntrinsics c;
  c.distortion = model;
  c.fx = fx;
  c.fy = fy;
  c.cx = cx;
  c.cy = cy;
  c.width = w;
  c.height = h;
  c.distortion_coeffs = std::move(coeffs);
  return c;
}

// EuRoC cam0 (Kalibr radtan).
CameraIntrinsics eurocRadtan() {
  return intrinsics(DistortionModel::kRadtan, 458.654, 457.296, 367.215, 248.375, 752, 480,
                    {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05});
}
// Strong barrel distortion with visible tangential terms, off-centre principal point.
CameraIntrinsics strongRadtan() {
  return intrinsics(DistortionModel::kRadtan, 380.0, 395.0, 350.0, 260.0, 752, 480, {-0.42, 0.18, 2.5e-3, -1.8e-3});
}
// TUM-VI cam0 (Kalibr equidistant, 195 deg lens: the image corners lie beyond
// 90 deg from the axis and have no normalized coordinates).
CameraIntrinsics tumviEquidistant() {
  return intrinsics(DistortionModel::kEquidistant, 190.978, 190.973, 254.932, 256.897, 512, 512,
                    {0.0034823894, 0.000715034, -0.0020532361, 0.000202935});
}
// A wide-angle equidistant lens whose whole image stays within 90 deg of the
// axis (TUM-VI coefficients, longer focal length), so every pixel has
// normalized coordinates.
CameraIntrinsics wideEquidistant() {
  return intrinsics(DistortionModel::kEquidistant, 350.0, 349.0, 371.5, 243.2, 752, 480,
                    {0.0034823894, 0.000715034, -0.0020532361, 0.000202935});
}
// Strong equidistant distortion: large coefficients of both signs.
CameraIntrinsics strongEquidistant() {
  return intrinsics(DistortionModel::kEquidistant, 330.0, 320.0, 380.0, 235.0, 752, 480, {-0.12, 0.06, -0.02, 0.004});
}

cv::Mat cameraMatrix(const CameraIntrinsics& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0);
}
cv::Mat distCoeffs(const CameraIntrinsics& c) {
  return (cv::Mat_<double>(1, 4) << c.distortion_coeffs[0], c.distortion_coeffs[1], c.distortion_coeffs[2],
          c.distortion_coeffs[3]);
}

/// Random points in front of the camera whose normalized radius stays within
/// max_r (a little beyond the image for the cameras above), fixed seed.
std::vector<Vec3> randomPoints(std::mt19937& rng, int n, double max_r) {
  std::uniform_real_distribution<double> coord(-max_r, max_r);
  std::uniform_real_distribution<double> depth(0.3, 30.0);
  std::vector<Vec3> points;
  while (static_cast<int>(points.size()) < n) {
    const Vec2 xy(coord(rng), coord(rng));
    if (xy.norm() > max_r) continue;
    const double z = depth(rng);
    points.emplace_back(xy.x() * z, xy.y() * z, z);
  }
  return points;
}

/// Pixels on a grid over the whole image, including the four corner pixels
/// and the outermost rows and columns.
std::vector<Vec2> imageGrid(const CameraModel& cam, int steps) {
  std::vector<Vec2> uvs;
  for (int i = 0; i <= steps; ++i) {
    for (int j = 0; j <= steps; ++j) {
      uvs.emplace_back((cam.width() - 1) * static_cast<double>(i) / steps,
                       (cam.height() - 1) * static_cast<double>(j) / steps);
    }
  }
  return uvs;
}

void checkProjectJacobian(const CameraModel& cam, const Vec3& p_C, const char* what) {
  INFO(what << " at p_C = " << p_C.transpose());
  Mat23 J;
  const std::optional<Vec2> uv = cam.project(p_C, &J);
  REQUIRE(uv);
  const MatX num = numericalJacobian(
      [&](const VecX& d) -> VecX {
        const std::optional<Vec2> uv_d = cam.project(p_C + d);
        REQUIRE(uv_d);
        return *uv_d - *uv;
      },
      3);
  requireJacobianNear(J, num, 1e-6, 1e-8, "d_uv_d_pC");
}

void checkDistortJacobian(const CameraModel& cam, const Vec2& xy, const char* what) {
  INFO(what << " at xy = " << xy.transpose());
  Mat2 J;
  const Vec2 uv = cam.distort(xy, &J);
  CHECK((cam.distort(xy) - uv).norm() == 0.0);  // the Jacobian does not change the value
  const MatX num = numericalJacobian([&](const VecX& d) -> VecX { return cam.distort(xy + d) - uv; }, 2);
  requireJacobianNear(J, num, 1e-6, 1e-8, "d_uv_d_xy");
}

/// Normalized coordinates of a pixel, must succeed.
Vec2 undistortOk(const CameraModel& cam, const Vec2& uv) {
  const std::optional<Vec2> xy = cam.undistort(uv);
  INFO("uv = " << uv.transpose());
  REQUIRE(xy);
  return *xy;
}

}  // namespace

TEST_CASE("makeCamera builds the model the intrinsics name", "[camera]") {
  const CameraIntrinsics radtan = eurocRadtan();
  const std::unique_ptr<CameraModel> cam = makeCamera(radtan);
  CHECK(dynamic_cast<const PinholeRadtanCamera*>(cam.get()) != nullptr);
  CHECK(cam->width() == 752);
  CHECK(cam->height() == 480);
  CHECK(cam->intrinsics().fx == radtan.fx);
  CHECK(cam->intrinsics().distortion_coeffs == radtan.distortion_coeffs);
  CHECK(dynamic_cast<const EquidistantCamera*>(makeCamera(tumviEquidistant()).get()) != nullptr);
  // A model class refuses intrinsics of the other model.
  CHECK_THROWS_AS(PinholeRadtanCamera(tumviEquidistant()), std::invalid_argument);
  CHECK_THROWS_AS(EquidistantCamera(eurocRadtan()), std::invalid_argument);
}

TEST_CASE("radtan project matches cv::projectPoints", "[camera]") {
  for (const CameraIntrinsics& c : {eurocRadtan(), strongRadtan()}) {
    const PinholeRadtanCamera cam(c);
    std::mt19937 rng(7);
    const std::vector<Vec3> points = randomPoints(rng, 2000, 1.0);
    std::vector<cv::Point3d> cv_points;
    for (const Vec3& p : points) cv_points.emplace_back(p.x(), p.y(), p.z());
    std::vector<cv::Point2d> cv_uv;
    cv::projectPoints(cv_points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cameraMatrix(c), distCoeffs(c), cv_uv);
    double max_err = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::optional<Vec2> uv = cam.project(points[i]);
      REQUIRE(uv);
      max_err = std::max(max_err, (*uv - Vec2(cv_uv[i].x, cv_uv[i].y)).norm());
    }
    INFO("fx = " << c.fx << ", max error " << max_err << " px");
    CHECK(max_err < 1e-9);
  }
}

TEST_CASE("equidistant project matches cv::fisheye::projectPoints", "[camera]") {
  for (const CameraIntrinsics& c : {tumviEquidistant(), strongEquidistant()}) {
    const EquidistantCamera cam(c);
    std::mt19937 rng(11);
    std::vector<Vec3> points = randomPoints(rng, 2000, 2.5);  // up to 68 deg off-axis
    points.emplace_back(0.0, 0.0, 2.0);                       // on the optical axis
    points.emplace_back(1e-12, -2e-12, 1.0);                  // next to it
    std::vector<cv::Point3d> cv_points;
    for (const Vec3& p : points) cv_points.emplace_back(p.x(), p.y(), p.z());
    std::vector<cv::Point2d> cv_uv;
    cv::fisheye::projectPoints(cv_points, cv_uv, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cameraMatrix(c),
                               distCoeffs(c));
    double max_err = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::optional<Vec2> uv = cam.project(points[i]);
      REQUIRE(uv);
      max_err = std::max(max_err, (*uv - Vec2(cv_uv[i].x, cv_uv[i].y)).norm());
    }
    INFO("fx = " << c.fx << ", max error " << max_err << " px");
    CHECK(max_err < 1e-9);
  }
}

TEST_CASE("project and distort Jacobians match numerical differentiation", "[camera]") {
  for (const CameraIntrinsics& c :
       {eurocRadtan(), strongRadtan(), tumviEquidistant(), wideEquidistant(), strongEquidistant()}) {
    const std::unique_ptr<CameraModel> cam = makeCamera(c);
    INFO((c.distortion == DistortionModel::kRadtan ? "radtan" : "equidistant") << " fx = " << c.fx);
    checkProjectJacobian(*cam, Vec3(0.0, 0.0, 2.0), "optical axis");
    checkProjectJacobian(*cam, Vec3(0.05, -0.03, 1.5), "centre");
    checkDistortJacobian(*cam, Vec2(0.0, 0.0), "optical axis");
    checkDistortJacobian(*cam, Vec2(0.02, -0.01), "centre");
    // Just inside each corner pixel (strongest distortion in the image).
    const Vec2 corners[] = {{1.0, 1.0},
                            {cam->width() - 2.0, 1.0},
                            {1.0, cam->height() - 2.0},
                            {cam->width() - 2.0, cam->height() - 2.0}};
    for (const Vec2& uv : corners) {
      // TUM-VI's corners are beyond 90 deg; use the farthest pixel toward
      // each corner that still undistorts.
      Vec2 uv_in = uv;
      const Vec2 centre(c.cx, c.cy);
      while (!cam->undistort(uv_in)) uv_in = centre + 0.98 * (uv_in - centre);
      const Vec2 xy = undistortOk(*cam, uv_in);
      checkDistortJacobian(*cam, xy, "corner");
      checkProjectJacobian(*cam, 3.0 * Vec3(xy.x(), xy.y(), 1.0), "corner");
    }
  }
}

TEST_CASE("equidistant Jacobians stay exact around theta = 0", "[camera]") {
  const EquidistantCamera cam(strongEquidistant());
  // On the axis, below the small-radius switch, just above it, and a bit off.
  for (const Vec2& xy : {Vec2(0.0, 0.0), Vec2(3e-11, -4e-11), Vec2(2e-10, 1e-10), Vec2(1e-7, 3e-7),
                         Vec2(-1e-4, 2e-4)}) {
    Mat2 J;
    cam.distort(xy, &J);
    // Near the axis the lens is a pure pinhole: d_uv_d_xy -> diag(fx, fy).
    CHECK(std::abs(J(0, 0) - cam.intrinsics().fx) < 1e-3);
    CHECK(std::abs(J(1, 1) - cam.intrinsics().fy) < 1e-3);
    CHECK(std::abs(J(0, 1)) < 1e-3);
    CHECK(J.allFinite());
    checkDistortJacobian(cam, xy, "near axis");
    checkProjectJacobian(cam, Vec3(xy.x(), xy.y(), 1.0) * 0.8, "near axis");
  }
}

TEST_CASE("undistort inverts distort over the whole image and agrees with OpenCV", "[camera]") {
  const cv::TermCriteria many_iterations(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-15);
  for (const CameraIntrinsics& c : {eurocRadtan(), strongRadtan(), wideEquidistant(), strongEquidistant()}) {
    const bool radtan = c.distortion == DistortionModel::kRadtan;
    INFO((radtan ? "radtan" : "equidistant") << " fx = " << c.fx);
    const std::unique_ptr<CameraModel> cam = makeCamera(c);

    // distort(undistort(uv)) == uv on every grid pixel, corners included.
    const std::vector<Vec2> grid = imageGrid(*cam, 24);
    std::vector<Vec2> xys;
    double max_px_err = 0.0;
    for (const Vec2& uv : grid) {
      xys.push_back(undistortOk(*cam, uv));
      max_px_err = std::max(max_px_err, (cam->distort(xys.back()) - uv).norm());
    }
    CHECK(max_px_err < 1e-9);

    // OpenCV's iterative undistortion, run to convergence, gives the same points.
    std::vector<cv::Point2d> cv_in, cv_out;
    for (const Vec2& uv : grid) cv_in.emplace_back(uv.x(), uv.y());
    if (radtan) {
      cv::undistortPoints(cv_in, cv_out, cameraMatrix(c), distCoeffs(c), cv::noArray(), cv::noArray(),
                          many_iterations);
    } else {
      cv::fisheye::undistortPoints(cv_in, cv_out, cameraMatrix(c), distCoeffs(c), cv::noArray(), cv::noArray(),
                                   many_iterations);
    }
    // OpenCV's radtan solver is a fixed-point iteration that fails near the
    // corners of a strongly distorted image (its answer reprojects 100+ px
    // off); compare where OpenCV's own answer reprojects (checked with
    // OpenCV's projection), and count the rest.
    std::vector<cv::Point3d> cv_rays;
    for (const cv::Point2d& xy : cv_out) cv_rays.emplace_back(xy.x, xy.y, 1.0);
    std::vector<cv::Point2d> cv_reprojected;
    if (radtan) {
      cv::projectPoints(cv_rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cameraMatrix(c), distCoeffs(c),
                        cv_reprojected);
    } else {
      cv::fisheye::projectPoints(cv_rays, cv_reprojected, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cameraMatrix(c),
                                 distCoeffs(c));
    }
    double max_cv_err = 0.0;
    std::size_t cv_failed = 0;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      if (std::hypot(cv_reprojected[i].x - grid[i].x(), cv_reprojected[i].y - grid[i].y()) > 1e-7) {
        ++cv_failed;
        continue;
      }
      max_cv_err = std::max(max_cv_err, (xys[i] - Vec2(cv_out[i].x, cv_out[i].y)).norm());
    }
    INFO("largest difference to OpenCV " << max_cv_err << ", OpenCV failed on " << cv_failed << " of "
                                         << grid.size() << " pixels");
    CHECK(max_cv_err < 2e-9);  // OpenCV stops within 1e-7 px
    CHECK(cv_failed < grid.size() / 10);
    if (c.fx == eurocRadtan().fx || !radtan) CHECK(cv_failed == 0);

    // undistort(distort(xy)) == xy for random points that land in the image.
    std::mt19937 rng(3);
    int checked = 0;
    double max_xy_err = 0.0;
    for (const Vec3& p : randomPoints(rng, 3000, 2.5)) {
      const Vec2 xy(p.x() / p.z(), p.y() / p.z());
      const std::optional<Vec2> uv = cam->project(p);
      if (!uv || !cam->inImage(*uv)) continue;
      max_xy_err = std::max(max_xy_err, (undistortOk(*cam, *uv) - xy).norm());
      ++checked;
    }
    CHECK(checked > 300);
    CHECK(max_xy_err < 1e-11);
  }
}

TEST_CASE("unprojectBearing gives the unit ray that projects back to the pixel", "[camera]") {
  for (const CameraIntrinsics& c : {strongRadtan(), strongEquidistant()}) {
    const std::unique_ptr<CameraModel> cam = makeCamera(c);
    for (const Vec2& uv : imageGrid(*cam, 6)) {
      const std::optional<Vec3> f_C = cam->unprojectBearing(uv);
      REQUIRE(f_C);
      CHECK(std::abs(f_C->norm() - 1.0) < 1e-14);
      CHECK(f_C->z() > 0.0);
      const std::optional<Vec2> uv_back = cam->project(4.0 * *f_C);
      REQUIRE(uv_back);
      CHECK((*uv_back - uv).norm() < 1e-9);
    }
  }
}

TEST_CASE("undistort reports a pixel that the distortion cannot reach", "[camera]") {
  SECTION("radtan with a huge negative k1") {
    // r_d = r (1 - 0.5 r^2) peaks at r = sqrt(2/3), r_d = 0.544: farther pixels have no preimage.
    const PinholeRadtanCamera cam(
        intrinsics(DistortionModel::kRadtan, 400.0, 400.0, 376.0, 240.0, 752, 480, {-0.5, 0.0, 0.0, 0.0}));
    CHECK(cam.maxNormalizedRadius() == Approx(std::sqrt(2.0 / 3.0)).epsilon(1e-12));
    CHECK_FALSE(cam.undistort(Vec2(0.0, 0.0)));               // corner: r_d = 1.11
    CHECK_FALSE(cam.undistort(Vec2(376.0 + 0.56 * 400, 240.0)));  // just past the peak
    CHECK_FALSE(cam.unprojectBearing(Vec2(751.0, 479.0)));
    // Just below the peak there is a preimage, and it is the unfolded one.
    const Vec2 uv_inside(376.0 + 0.54 * 400.0, 240.0);
    const Vec2 xy = undistortOk(cam, uv_inside);
    CHECK(xy.norm() < cam.maxNormalizedRadius());
    CHECK((cam.distort(xy) - uv_inside).norm() < 1e-9);
    // Fold-back: a point at r = 1.5 lands inside the image through the raw
    // polynomial, but project refuses it.
    const Vec2 folded = cam.distort(Vec2(1.5, 0.0));
    CHECK(cam.inImage(folded));
    CHECK_FALSE(cam.project(Vec3(1.5, 0.0, 1.0)));
  }
  SECTION("equidistant with a huge negative k1") {
    // theta_d = theta (1 - 0.5 theta^2) peaks at theta = sqrt(2/3).
    const EquidistantCamera cam(
        intrinsics(DistortionModel::kEquidistant, 300.0, 300.0, 376.0, 240.0, 752, 480, {-0.5, 0.0, 0.0, 0.0}));
    CHECK(cam.maxTheta() == Approx(std::sqrt(2.0 / 3.0)).epsilon(1e-9));
    CHECK_FALSE(cam.undistort(Vec2(0.0, 0.0)));
    CHECK_FALSE(cam.undistort(Vec2(376.0 + 0.55 * 300.0, 240.0)));
    const Vec2 uv_inside(376.0 + 0.53 * 300.0, 240.0);
    const Vec2 xy = undistortOk(cam, uv_inside);
    CHECK(std::atan(xy.norm()) < cam.maxTheta());
    CHECK((cam.distort(xy) - uv_inside).norm() < 1e-9);
    CHECK_FALSE(cam.project(Vec3(std::tan(1.2), 0.0, 1.0)));  // theta = 1.2 rad, past the peak
  }
  SECTION("fisheye corners beyond 90 degrees have no normalized coordinates") {
    const EquidistantCamera tumvi(tumviEquidistant());
    CHECK_FALSE(tumvi.undistort(Vec2(0.0, 0.0)));  // theta_d = 1.89 rad
    CHECK_FALSE(tumvi.unprojectBearing(Vec2(511.0, 511.0)));
    CHECK(tumvi.undistort(Vec2(0.0, 256.0)));  // edge midpoint: theta_d = 1.33 rad
    // Intel T265-like lens: the image circle ends inside the sensor.
    const EquidistantCamera cam(intrinsics(DistortionModel::kEquidistant, 285.0, 285.0, 424.0, 400.0, 848, 800,
                                           {-0.0073, 0.0427, -0.0411, 0.0074}));
    CHECK(cam.maxTheta() == Approx(2.0 * std::atan(1.0)));  // pi / 2: no fold before 90 deg
    CHECK_FALSE(cam.undistort(Vec2(0.0, 0.0)));  // theta_d = 2.04 rad
    CHECK(cam.undistort(Vec2(424.0, 400.0)));
    CHECK(cam.undistort(Vec2(424.0 + 1.3 * 285.0, 400.0)));  // theta ~ 80 deg
  }
  SECTION("non-finite pixels") {
    const PinholeRadtanCamera cam(eurocRadtan());
    CHECK_FALSE(cam.undistort(Vec2(std::numeric_limits<double>::quiet_NaN(), 10.0)));
    CHECK_FALSE(cam.undistort(Vec2(std::numeric_limits<double>::infinity(), 10.0)));
  }
}

TEST_CASE("project refuses points behind or on the camera plane", "[camera]") {
  for (const CameraIntrinsics& c : {eurocRadtan(), tumviEquidistant()}) {
    const std::unique_ptr<CameraModel> cam = makeCamera(c);
    Mat23 J = Mat23::Constant(7.0);
    CHECK_FALSE(cam->project(Vec3(0.0, 0.0, -1.0), &J));
    CHECK_FALSE(cam->project(Vec3(0.1, 0.2, -1e-3)));
    CHECK_FALSE(cam->project(Vec3(1.0, 0.0, 0.0)));
    CHECK_FALSE(cam->project(Vec3(0.0, 0.0, 0.5 * kMinProjectionDepth)));
    CHECK_FALSE(cam->project(Vec3(0.0, 0.0, std::numeric_limits<double>::quiet_NaN())));
    CHECK_FALSE(cam->project(Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0)));
    CHECK(J == Mat23::Constant(7.0));  // untouched on failure
    CHECK(cam->project(Vec3(0.0, 0.0, 2.0 * kMinProjectionDepth)));
    CHECK(cam->project(Vec3(0.0, 0.0, 1.0)));
  }
}

TEST_CASE("inImage honours the pixel-centre convention and the border", "[camera]") {
  const std::unique_ptr<CameraModel> cam = makeCamera(eurocRadtan());  // 752 x 480
  CHECK(cam->inImage(Vec2(0.0, 0.0)));
  CHECK(cam->inImage(Vec2(751.0, 479.0)));
  CHECK_FALSE(cam->inImage(Vec2(-0.01, 10.0)));
  CHECK_FALSE(cam->inImage(Vec2(10.0, 479.01)));
  CHECK_FALSE(cam->inImage(Vec2(751.01, 10.0)));
  CHECK(cam->inImage(Vec2(10.0, 10.0), 10.0));
  CHECK_FALSE(cam->inImage(Vec2(9.9, 100.0), 10.0));
  CHECK_FALSE(cam->inImage(Vec2(100.0, 469.1), 10.0));
  CHECK_FALSE(cam->inImage(Vec2(std::numeric_limits<double>::quiet_NaN(), 10.0)));
}

TEST_CASE("makeCamera rejects each bad field with a message naming it", "[camera]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    void (*spoil)(CameraIntrinsics&, double nan, double inf);
  };
  const Case cases[] = {
      {"fx", [](CameraIntrinsics& c, double, double) { c.fx = 0.0; }},
      {"fx", [](CameraIntrinsics& c, double, double) { c.fx = -400.0; }},
      {"fx", [](CameraIntrinsics& c, double n, double) { c.fx = n; }},
      {"fx", [](CameraIntrinsics& c, double, double i) { c.fx = i; }},
      {"fy", [](CameraIntrinsics& c, double, double) { c.fy = -1.0; }},
      {"fy", [](CameraIntrinsics& c, double n, double) { c.fy = n; }},
      {"cx", [](CameraIntrinsics& c, double, double) { c.cx = -1.0; }},
      {"cx", [](CameraIntrinsics& c, double, double) { c.cx = 752.0; }},
      {"cx", [](CameraIntrinsics& c, double n, double) { c.cx = n; }},
      {"cy", [](CameraIntrinsics& c, double, double) { c.cy = 480.5; }},
      {"cy", [](CameraIntrinsics& c, double, double i) { c.cy = i; }},
      {"resolution", [](CameraIntrinsics& c, double, double) { c.width = 0; }},
      {"resolution", [](CameraIntrinsics& c, double, double) { c.height = -480; }},
      {"distortion_coeffs", [](CameraIntrinsics& c, double, double) { c.distortion_coeffs.pop_back(); }},
      {"distortion_coeffs", [](CameraIntrinsics& c, double, double) { c.distortion_coeffs.push_back(0.0); }},
      {"distortion_coeffs", [](CameraIntrinsics& c, double, double) { c.distortion_coeffs.clear(); }},
      {"distortion_coeffs[2]", [](CameraIntrinsics& c, double n, double) { c.distortion_coeffs[2] = n; }},
      {"distortion_coeffs[0]", [](CameraIntrinsics& c, double, double i) { c.distortion_coeffs[0] = -i; }},
      {"distortion model",
       [](CameraIntrinsics& c, double, double) { c.distortion = static_cast<DistortionModel>(7); }},
  };
  CHECK(cameraIntrinsicsProblem(eurocRadtan()).empty());
  CHECK_NOTHROW(makeCamera(eurocRadtan()));
  for (const Case& k : cases) {
    for (const CameraIntrinsics& good : {eurocRadtan(), tumviEquidistant()}) {
      CameraIntrinsics bad = good;
      bad.width = 752;
      bad.height = 480;
      bad.cx = 300.0;
      bad.cy = 200.0;
      REQUIRE(cameraIntrinsicsProblem(bad).empty());
      k.spoil(bad, nan, inf);
      INFO("field " << k.field << ": " << cameraIntrinsicsProblem(bad));
      CHECK_THROWS_AS(makeCamera(bad), std::invalid_argument);
      CHECK_THROWS_WITH(makeCamera(bad), Catch::Contains(k.field));
    }
  }
}
