#pragma once
/// Plain intrinsic parameters of a camera, as Kalibr writes them; the config
/// loader fills this, makeCamera (camera_model.h) turns it into a model.
#include <string>
#include <vector>

namespace skidvio {

enum class DistortionModel {
  kRadtan,       ///< pinhole + radial-tangential (plumb_bob): k1, k2, p1, p2
  kEquidistant,  ///< pinhole + equidistant (fisheye): k1, k2, k3, k4
};

struct CameraIntrinsics {
  DistortionModel distortion = DistortionModel::kRadtan;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  ///< px (Kalibr `intrinsics: [fu, fv, pu, pv]`)
  std::vector<double> distortion_coeffs;       ///< 4 values (Kalibr `distortion_coeffs`)
  int width = 0, height = 0;                   ///< px (Kalibr `resolution: [w, h]`)
};

}  // namespace skidvio
