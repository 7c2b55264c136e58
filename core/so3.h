#pragma once
/// SO(3) helpers: the one place where the rotation conventions live.
///
/// Conventions (DESIGN.md section 1): Hamilton quaternions, rotation matrices
/// R_A_B mapping B into A, right (local) perturbation R = R_hat * Exp(dtheta).
/// Derivations: docs/so3.md.
#include "core/types.h"

namespace skidvio {

/// [v]x, so that skew(a) * b == a.cross(b).
Mat3 skew(const Vec3& v);

/// The vector of a skew-symmetric matrix (inverse of skew).
Vec3 unskew(const Mat3& S);

/// Rodrigues' formula; exact to machine precision for any angle.
Mat3 Exp(const Vec3& phi);

/// Quaternion form of Exp.
Quat ExpQuat(const Vec3& phi);

/// Inverse of Exp with angle in [0, pi]. Goes through the quaternion and
/// atan2, so it is accurate both near 0 and near pi (where the trace formula
/// loses all precision). R must be a rotation up to rounding.
Vec3 Log(const Mat3& R);
Vec3 Log(const Quat& q);

/// Right Jacobian: Exp(phi + dphi) ~= Exp(phi) Exp(Jr(phi) dphi).
Mat3 rightJacobian(const Vec3& phi);

/// Inverse of the right Jacobian: Log(Exp(phi) Exp(dphi)) ~= phi + Jr^-1(phi) dphi.
/// Finite for |phi| < 2 pi.
Mat3 rightJacobianInverse(const Vec3& phi);

/// Left Jacobian Jl(phi) = Jr(-phi): Exp(phi + dphi) ~= Exp(Jl(phi) dphi) Exp(phi).
Mat3 leftJacobian(const Vec3& phi);

/// Nearest rotation matrix (polar decomposition through SVD).
Mat3 orthonormalize(const Mat3& R);

}  // namespace skidvio
