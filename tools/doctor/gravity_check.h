#pragma once
/// Gravity as the IMU sees it (docs/doctor.md "Gravity"): at rest the mean
/// specific force is g pointing up, so through the config's T_I_O
/// (R_O_I = T_I_O.R^T) it must lie along +z of O (robot z up). An angle of
/// tens of degrees means T_I_O's rotation is wrong; the axis-aligned
/// rotation that best explains the measurement is the suggestion.
#include <array>
#include <optional>

#include "core/types.h"

namespace skidvio {

struct GravityCheck {
  bool at_rest = false;           ///< false: the mean over the whole run (no still period)
  Vec3 mean_specific_force_I = Vec3::Zero();  ///< m/s^2, frame I
  double magnitude = 0.0;         ///< m/s^2
  double magnitude_error = 0.0;   ///< m/s^2, magnitude - the config's gravity_magnitude
  Vec3 up_I = Vec3::UnitZ();      ///< measured up, unit, frame I
  Vec3 up_O = Vec3::UnitZ();      ///< measured up through the config's R_O_I, unit
  double tilt_deg = 0.0;          ///< angle between up_O and +z of O
};

/// Compares the mean specific force (frame I) with +z of O through R_O_I.
GravityCheck checkGravity(const Vec3& mean_specific_force_I, bool at_rest, const Mat3& R_O_I,
                          double gravity_magnitude);

/// The 24 rotations whose matrices have one entry +-1 per row and column.
const std::array<Mat3, 24>& axisAlignedRotations();

/// The axis-aligned R_O_I that puts up_I (unit, frame I) nearest to +z of O.
/// Gravity does not fix the rotation about z: among the four rotations that
/// do the best, the one whose x row (O's forward axis in I) is nearest to
/// forward_I when it is given (estimateForwardAxis), else the one nearest to
/// R_O_I_current.
Mat3 bestAxisAlignedRotation(const Vec3& up_I, const std::optional<Vec3>& forward_I, const Mat3& R_O_I_current);

/// Angle of a rotation matrix, degrees.
double rotationAngleDeg(const Mat3& R);

}  // namespace skidvio
