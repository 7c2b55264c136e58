#include "core/camera_model.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/equidistant_camera.h"
#include "core/pinhole_radtan_camera.h"

namespace skidvio {

CameraModel::CameraModel(const CameraIntrinsics& intrinsics)
    : intrinsics_(intrinsics), max_normalized_radius_(std::numeric_limits<double>::infinity()) {
  validateCameraIntrinsics(intrinsics);
  fx_ = intrinsics.fx;
  fy_ = intrinsics.fy;
  cx_ = intrinsics.cx;
  cy_ = intrinsics.cy;
  for (int i = 0; i < 4; ++i) k_[i] = intrinsics.distortion_coeffs[static_cast<std::size_t>(i)];
}

std::optional<Vec2> CameraModel::project(const Vec3& p_C, Mat23* d_uv_d_pC) const {
  const double z = p_C.z();
  if (!(z >= kMinProjectionDepth)) return std::nullopt;  // also rejects NaN
  const double inv_z = 1.0 / z;
  const Vec2 xy(p_C.x() * inv_z, p_C.y() * inv_z);
  const double r2 = xy.squaredNorm();
  if (!(r2 <= max_normalized_radius_ * max_normalized_radius_)) return std::nullopt;

  if (!d_uv_d_pC) {
    const Vec2 uv = distort(xy);
    if (!uv.allFinite()) return std::nullopt;
    return uv;
  }
  Mat2 d_uv_d_xy;
  const Vec2 uv = distort(xy, &d_uv_d_xy);
  if (!uv.allFinite()) return std::nullopt;
  // d_xy_d_pC = [1/z, 0, -x/z^2; 0, 1/z, -y/z^2]
  Mat23 d_xy_d_pC;
  d_xy_d_pC << inv_z, 0.0, -xy.x() * inv_z, 0.0, inv_z, -xy.y() * inv_z;
  *d_uv_d_pC = d_uv_d_xy * d_xy_d_pC;
  return uv;
}

std::optional<Vec3> CameraModel::unprojectBearing(const Vec2& uv) const {
  const std::optional<Vec2> xy = undistort(uv);
  if (!xy) return std::nullopt;
  return Vec3(xy->x(), xy->y(), 1.0).normalized();
}

bool CameraModel::inImage(const Vec2& uv, double border_px) const {
  return uv.x() >= border_px && uv.y() >= border_px && uv.x() <= intrinsics_.width - 1 - border_px &&
         uv.y() <= intrinsics_.height - 1 - border_px;
}

std::string cameraIntrinsicsProblem(const CameraIntrinsics& in) {
  std::ostringstream out;
  const auto bad = [](double x) { return !std::isfinite(x); };
  if (in.distortion != DistortionModel::kRadtan && in.distortion != DistortionModel::kEquidistant) {
    out << "camera distortion model " << static_cast<int>(in.distortion)
        << " is unknown; expected radtan or equidistant";
  } else if (in.width <= 0 || in.height <= 0) {
    out << "camera resolution " << in.width << " x " << in.height
        << " px must be positive (Kalibr resolution: [width, height])";
  } else if (bad(in.fx) || in.fx <= 0.0) {
    out << "camera focal length fx = " << in.fx << " px must be positive and finite (Kalibr intrinsics[0], fu)";
  } else if (bad(in.fy) || in.fy <= 0.0) {
    out << "camera focal length fy = " << in.fy << " px must be positive and finite (Kalibr intrinsics[1], fv)";
  } else if (bad(in.cx) || in.cx < 0.0 || in.cx >= in.width) {
    out << "camera principal point cx = " << in.cx << " px must lie inside the image, in [0, " << in.width
        << ") (Kalibr intrinsics[2], pu)";
  } else if (bad(in.cy) || in.cy < 0.0 || in.cy >= in.height) {
    out << "camera principal point cy = " << in.cy << " px must lie inside the image, in [0, " << in.height
        << ") (Kalibr intrinsics[3], pv)";
  } else if (in.distortion_coeffs.size() != 4) {
    out << "camera distortion_coeffs has " << in.distortion_coeffs.size() << " values, expected exactly 4 ("
        << (in.distortion == DistortionModel::kRadtan ? "k1, k2, p1, p2" : "k1, k2, k3, k4") << ")";
  } else {
    for (std::size_t i = 0; i < in.distortion_coeffs.size(); ++i) {
      if (bad(in.distortion_coeffs[i])) {
        out << "camera distortion_coeffs[" << i << "] = " << in.distortion_coeffs[i] << " is not finite";
        break;
      }
    }
  }
  return out.str();
}

void validateCameraIntrinsics(const CameraIntrinsics& intrinsics) {
  const std::string problem = cameraIntrinsicsProblem(intrinsics);
  if (!problem.empty()) throw std::invalid_argument(problem);
}

std::unique_ptr<CameraModel> makeCamera(const CameraIntrinsics& intrinsics) {
  validateCameraIntrinsics(intrinsics);
  switch (intrinsics.distortion) {
    case DistortionModel::kRadtan:
      return std::make_unique<PinholeRadtanCamera>(intrinsics);
    case DistortionModel::kEquidistant:
      return std::make_unique<EquidistantCamera>(intrinsics);
  }
  throw std::invalid_argument("camera distortion model is unknown; expected radtan or equidistant");
}

}  // namespace skidvio
