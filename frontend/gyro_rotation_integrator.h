#pragma once
/// The IMU's rotation between two camera frames, integrated from the gyro:
/// the prior for rotation-aided KLT (docs/frontend.md "Rotation-aided
/// tracking"). Mean only, no covariance; the filter does the real work.
#include "core/sensor_data.h"
#include "core/types.h"

namespace skidvio {

class GyroRotationIntegrator {
 public:
  /// Starts a new interval at t_ns: the rotation since then is the identity.
  /// The last sample added is kept, so the part of its interval after t_ns
  /// counts towards the new one.
  void restart(TimeNs t_ns);

  /// Adds a gyro sample (times increasing; an older or equal one is ignored).
  /// The bias-corrected rate w_m - b_g (rad/s, frame I) is integrated over
  /// the part of [previous sample, this sample] after the interval start,
  /// with the mean of both rates: R_I0_I <- R_I0_I Exp(w dt).
  void add(const ImuSample& sample, const Vec3& b_g);

  /// True once restart has been called.
  bool started() const { return started_; }

  /// R_I0_It: rotates vectors of I at t_ns into I at the interval start.
  /// Past the last sample the last rate is held; a t_ns before the last
  /// sample gets the rotation up to the last sample.
  Mat3 rotationAt(TimeNs t_ns) const;

 private:
  bool started_ = false;
  TimeNs start_ns_ = 0;
  Mat3 R_I0_I_ = Mat3::Identity();  ///< up to last_t_ns_ (or the start, if later)
  bool has_last_ = false;
  TimeNs last_t_ns_ = 0;
  Vec3 last_w_ = Vec3::Zero();  ///< bias-corrected, rad/s
};

/// The camera rotation R_C1_C0 (rotates C0 vectors into C1) from the IMU
/// rotation R_I0_I1 between the two frames and the extrinsic R_I_C:
/// R_C0_C1 = R_I_C^T R_I0_I1 R_I_C, and R_C1_C0 its transpose.
Mat3 cameraRotationFromImu(const Mat3& R_I0_I1, const Mat3& R_I_C);

}  // namespace skidvio
