#include "ba_test.h"

#include <memory>
#include <random>

#include "filter/odometry_preintegrator.h"
#include "support/numerical_jacobian.h"
#include "factor_check.h"
#include "tools/ba/ba_parameters.h"
#include "tools/ba/capture_time_reprojection.h"
#include "tools/ba/first_estimate_jacobians.h"
#include "tools/ba/imu_factor.h"
#include "tools/ba/linear_prior.h"
#include "tools/ba/manifold_factor.h"
#include "tools/ba/odometry_factor.h"
#include "tools/ba/pose_manifold.h"
#include "tools/ba/random_walk_factors.h"
#include "tools/ba/reprojection_factor.h"
#include "tools/ba/xi_direction_manifold.h"
#include "tools/ba/zero_velocity_factor.h"

using namespace skidvio;
using namespace skidvio::ba;
using skidvio::test::BlockValue;
using skidvio::test::checkFactorJacobians;
using skidvio::test::evaluateResidual;

namespace {

const PoseManifold kPoseManifold;

Vec3 randomVec(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return Vec3(n(rng), n(rng), n(rng));
}

Pose randomPose(std::mt19937& rng) { return Pose(Exp(randomVec(rng, 1.0)), randomVec(rng, 3.0)); }

BlockValue poseValue(const Pose& T) {
  BlockValue b{std::vector<double>(kPoseParamSize), &kPoseManifold};
  poseToParams(T, b.x.data());
  return b;
}

BlockValue vectorValue(const VecX& v) { return {std::vector<double>(v.data(), v.data() + v.size()), nullptr}; }

BlockValue speedBiasValue(const ImuState& x) {
  VecX sb(SpeedBias::kSize);
  sb << x.v_G_I, x.b_g, x.b_a;
  return vectorValue(sb);
}

// 200 Hz IMU readings of a rotating, accelerating body over [0, duration].
std::vector<ImuSample> imuSamples(double duration_s) {
  std::vector<ImuSample> s;
  for (int i = 0; i <= static_cast<int>(duration_s * 200.0) + 1; ++i) {
    const double t = i / 200.0;
    s.push_back({fromSeconds(t), Vec3(0.1 * std::sin(3 * t), 0.2, 0.3 * std::cos(2 * t)),
                 Vec3(1.0, 0.5 * std::sin(4 * t), 9.7 + 0.2 * t)});
  }
  return s;
}

ImuPropagator testPropagator() {
  PropagatorParams p;
  p.noise.sigma_gyro = 2e-3;
  p.noise.sigma_accel = 2e-2;
  return ImuPropagator(p);
}

ImuState testState(std::mt19937& rng) {
  ImuState x;
  x.R_G_I = Exp(randomVec(rng, 1.0));
  x.p_G_I = randomVec(rng, 2.0);
  x.v_G_I = randomVec(rng, 1.0);
  x.b_g = randomVec(rng, 0.01);
  x.b_a = randomVec(rng, 0.1);
  return x;
}

}  // namespace

TEST_CASE("BA pose manifold: Plus is core/pose.h's boxplus and Minus its inverse", "[ba]") {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const Pose T = randomPose(rng);
    Vec6 d;
    d << randomVec(rng, 0.5), randomVec(rng, 1.0);
    const BlockValue x = poseValue(T);
    std::vector<double> y(kPoseParamSize);
    REQUIRE(kPoseManifold.Plus(x.x.data(), d.data(), y.data()));
    const Pose expected = boxplus(T, d);
    const Pose got = poseFromParams(y.data());
    CHECK((got.R - expected.R).norm() < 1e-12);
    CHECK((got.p - expected.p).norm() < 1e-12);
    Vec6 back;
    REQUIRE(kPoseManifold.Minus(y.data(), x.x.data(), back.data()));
    CHECK((back - d).norm() < 1e-10);
  }
}

TEST_CASE("BA xi direction manifold moves xi along the track width only", "[ba]") {
  const XiDirectionManifold manifold;
  const Xi xi = differentialDriveXi(0.5);
  Xi moved;
  const double db = 0.1;
  manifold.Plus(xi.data(), &db, moved.data());
  CHECK((moved - differentialDriveXi(0.6)).norm() < 1e-15);
  double back = 0.0;
  manifold.Minus(moved.data(), xi.data(), &back);
  CHECK(back == Approx(db).margin(1e-15));
}

TEST_CASE("IMU preintegration equals the filter's propagation from any start state", "[ba][imu]") {
  std::mt19937 rng(5);
  const ImuPropagator propagator = testPropagator();
  const std::vector<ImuSample> samples = imuSamples(0.5);
  const TimeNs t0 = fromSeconds(0.013), t1 = fromSeconds(0.4137);
  for (int trial = 0; trial < 3; ++trial) {
    const ImuState x_i = testState(rng);
    const ImuState x_j = propagator.predictMean(x_i, samples, t0, t1);
    const ImuPreintegration pre = preintegrateImu(propagator, samples, t0, t1, x_i.b_g, x_i.b_a);
    const Vec15 r = imuResidual(pre, x_i, x_j, propagator.gravity());
    INFO("residual " << r.transpose());
    CHECK(r.norm() < 1e-10);
  }
}

TEST_CASE("IMU factor: the first-order bias correction tracks a re-preintegration", "[ba][imu]") {
  const ImuPropagator propagator = testPropagator();
  const std::vector<ImuSample> samples = imuSamples(0.5);
  const TimeNs t0 = 0, t1 = fromSeconds(0.4);
  ImuState x_i;
  const ImuPreintegration pre = preintegrateImu(propagator, samples, t0, t1, x_i.b_g, x_i.b_a);
  for (double scale : {1e-3, 1e-2}) {
    ImuState x_b = x_i;
    x_b.b_g = Vec3(1, -2, 0.5) * scale * 0.1;
    x_b.b_a = Vec3(-1, 0.5, 2) * scale;
    const ImuState x_j = propagator.predictMean(x_b, samples, t0, t1);
    // The residual of the truth with the linearized bias is second order in the bias change.
    const Vec15 r = imuResidual(pre, x_b, x_j, propagator.gravity());
    INFO("scale " << scale << " residual " << r.transpose());
    CHECK(r.head<9>().norm() < 50.0 * scale * scale);
  }
}

TEST_CASE("IMU factor Jacobians match numerical differentiation, away from the solution", "[ba][imu]") {
  std::mt19937 rng(7);
  const ImuPropagator propagator = testPropagator();
  const std::vector<ImuSample> samples = imuSamples(0.5);
  const TimeNs t0 = fromSeconds(0.02), t1 = fromSeconds(0.32);
  for (int trial = 0; trial < 3; ++trial) {
    const ImuState x_i = testState(rng);
    const ImuPreintegration pre =
        preintegrateImu(propagator, samples, t0, t1, x_i.b_g + randomVec(rng, 0.01), x_i.b_a + randomVec(rng, 0.1));
    ImuState x_j = propagator.predictMean(x_i, samples, t0, t1);
    x_j.R_G_I = x_j.R_G_I * Exp(randomVec(rng, 0.2));
    x_j.p_G_I += randomVec(rng, 0.3);
    x_j.v_G_I += randomVec(rng, 0.3);
    x_j.b_g += randomVec(rng, 0.01);
    const ImuFactor factor(pre, propagator.gravity());
    checkFactorJacobians(factor, {poseValue(x_i.pose()), speedBiasValue(x_i), poseValue(x_j.pose()), speedBiasValue(x_j)},
                         1e-5, 1e-5, "IMU");
  }
}

TEST_CASE("odometry factor Jacobians match numerical differentiation, with xi away from xi_lin", "[ba][odometry]") {
  std::mt19937 rng(11);
  std::vector<WheelSample> wheels;
  for (int i = 0; i <= 60; ++i) wheels.push_back({fromSeconds(i / 100.0), 0.8 + 0.1 * std::sin(i / 10.0), 1.1});
  Xi xi_lin;
  xi_lin << 0.04, 0.33, -0.29, 0.92, 0.87;
  OdometryNoise noise;
  const OdometryIncrement inc = preintegrateWheels(wheels, 0, fromSeconds(0.6), xi_lin, noise);
  Pose T_I_O(Exp(Vec3(0.01, -0.02, 0.03)), Vec3(-0.1, 0.02, -0.3));
  const OdometryFactor factor(inc, T_I_O);
  for (int trial = 0; trial < 3; ++trial) {
    const Pose T0 = randomPose(rng);
    const Pose T1 = boxplus(T0 * T_I_O * inc.T_Ob_Oe * T_I_O.inverse(), (Vec6() << randomVec(rng, 0.05), randomVec(rng, 0.1)).finished());
    Xi xi = xi_lin;
    xi += (Xi() << 0.01, -0.02, 0.015, 0.03, -0.02).finished();
    checkFactorJacobians(factor, {poseValue(T0), vectorValue(xi), poseValue(T1)}, 1e-5, 1e-5, "odometry");
  }
  // At the increment's own relative pose and xi_lin the residual is zero.
  const Pose T0 = randomPose(rng);
  const Pose T1 = T0 * T_I_O * inc.T_Ob_Oe * T_I_O.inverse();
  CHECK(evaluateResidual(factor, {poseValue(T0), vectorValue(xi_lin), poseValue(T1)}).norm() < 1e-9);
}

TEST_CASE("reprojection factor: zero at the truth, Jacobians match numerical differentiation", "[ba][reprojection]") {
  std::mt19937 rng(13);
  const Pose T_I_C(Exp(Vec3(-1.2, 0.05, -1.5)), Vec3(0.1, 0.02, 0.05));
  for (int trial = 0; trial < 4; ++trial) {
    const Pose T_G_Ih = randomPose(rng);
    const Pose T_G_Ij = boxplus(T_G_Ih, (Vec6() << randomVec(rng, 0.05), randomVec(rng, 0.3)).finished());
    const Pose T_G_Ch = T_G_Ih * T_I_C;
    const Vec3 p_Ch(0.3, -0.2, 4.0 + trial);
    const Vec3 p_Cj = (T_G_Ij * T_I_C).inverse() * (T_G_Ch * p_Ch);
    const Vec2 xy_h = p_Ch.head<2>() / p_Ch.z(), xy_j = p_Cj.head<2>() / p_Cj.z();
    const ReprojectionFactor factor(xy_h, xy_j, T_I_C, 1.0 / 450.0);
    const double rho = 1.0 / p_Ch.z();
    CHECK(evaluateResidual(factor, {poseValue(T_G_Ih), poseValue(T_G_Ij), vectorValue(VecX::Constant(1, rho))}).norm() <
          1e-9);
    CHECK(factor.targetDepth(poseValue(T_G_Ih).x.data(), poseValue(T_G_Ij).x.data(), rho) == Approx(p_Cj.z()));
    const Pose T_off = boxplus(T_G_Ij, (Vec6() << randomVec(rng, 0.01), randomVec(rng, 0.05)).finished());
    checkFactorJacobians(factor, {poseValue(T_G_Ih), poseValue(T_off), vectorValue(VecX::Constant(1, rho * 1.1))}, 1e-4,
                         1e-5, "reprojection");
  }
}

TEST_CASE("manifold factor Jacobians match numerical differentiation", "[ba][manifold]") {
  std::mt19937 rng(17);
  const Pose T_I_O(Exp(Vec3(0.01, -0.02, 0.03)), Vec3(-0.1, 0.02, -0.3));
  ManifoldAnchor anchor;
  anchor.p_G_A = Vec3(1.0, -2.0, 0.3);
  const ManifoldFactor factor(T_I_O, anchor, 0.02, 0.02);
  for (int trial = 0; trial < 3; ++trial) {
    Pose T_G_I(Exp(randomVec(rng, 0.1)), anchor.p_G_A + randomVec(rng, 1.0));
    Vec6 m;
    m << 0.02, -0.01, 0.03, 0.1, -0.05, 0.2;
    checkFactorJacobians(factor, {poseValue(T_G_I), vectorValue(m)}, 1e-6, 1e-6, "manifold");
  }
}

TEST_CASE("random-walk factors: values and Jacobians", "[ba][walk]") {
  const Vec5 sigma(1e-3, 2e-3, 3e-3, 1e-3, 1e-3);
  const XiRandomWalkFactor xi_walk(sigma, 0.25);
  const Xi a = differentialDriveXi(0.5), b = a + Xi::Constant(1e-3);
  const VecX r = evaluateResidual(xi_walk, {vectorValue(a), vectorValue(b)});
  for (int i = 0; i < 5; ++i) CHECK(r(i) == Approx(1e-3 / (sigma(i) * 0.5)));
  checkFactorJacobians(xi_walk, {vectorValue(a), vectorValue(b)}, 1e-6, 1e-6, "xi walk");

  const Vec3 delta_A(1.5, -0.5, 0.1);
  const ManifoldRandomWalkFactor m_walk(delta_A, Vec6::Constant(0.01));
  Vec6 m;
  m << 0.02, -0.01, 0.03, 0.1, -0.05, 0.2;
  // The same surface about the moved anchor has zero residual.
  CHECK(evaluateResidual(m_walk, {vectorValue(m), vectorValue(shiftManifoldOrigin(m, delta_A))}).norm() < 1e-12);
  checkFactorJacobians(m_walk, {vectorValue(m), vectorValue(m)}, 1e-6, 1e-6, "manifold walk");
}

TEST_CASE("zero-velocity factor Jacobians match numerical differentiation", "[ba][zupt]") {
  std::mt19937 rng(19);
  const ZeroVelocityFactor factor(Vec3(1e-3, -2e-3, 5e-4), 0.005, 0.005);
  const ImuState x = testState(rng);
  checkFactorJacobians(factor, {poseValue(x.pose()), speedBiasValue(x)}, 1e-5, 1e-6, "zero velocity");
}

TEST_CASE("Gaussian prior: cost is the Mahalanobis distance, Jacobians through the pose manifold", "[ba][prior]") {
  std::mt19937 rng(23);
  const Pose T = randomPose(rng);
  BlockValue pose = poseValue(T);
  Vec5 xi = differentialDriveXi(0.5);
  MatX C = MatX::Identity(11, 11) * 0.01;
  C(0, 1) = C(1, 0) = 0.004;
  C(7, 9) = C(9, 7) = -0.002;
  ParameterBlock pb{pose.x.data(), kPoseParamSize, &kPoseManifold};
  ParameterBlock xb{xi.data(), 5};
  const std::unique_ptr<LinearPrior> prior = gaussianPrior({pb, xb}, C);
  VecX d(11);
  d << randomVec(rng, 0.1), randomVec(rng, 0.1), 0.01, -0.02, 0.03, 0.0, 0.01;
  BlockValue moved_pose = pose;
  kPoseManifold.Plus(pose.x.data(), d.data(), moved_pose.x.data());
  const Vec5 moved_xi = xi + d.tail<5>();
  const VecX r = evaluateResidual(*prior, {moved_pose, vectorValue(moved_xi)});
  CHECK(r.squaredNorm() == Approx(d.dot(C.inverse() * d)).epsilon(1e-9));
  checkFactorJacobians(*prior, {pose, vectorValue(xi)}, 1e-6, 1e-6, "prior at its linearization point");
}

TEST_CASE("first-estimate Jacobians: the residual at the current values, the Jacobians at the first estimates",
          "[ba][fej]") {
  std::mt19937 rng(31);
  const ZeroVelocityFactor factor(Vec3(1e-3, -2e-3, 5e-4), 0.005, 0.005);
  const ImuState now = testState(rng), first = testState(rng);
  const BlockValue pose_first = poseValue(first.pose());
  const FirstEstimateJacobians fej(&factor, {pose_first.x.data(), nullptr});
  const std::vector<BlockValue> current = {poseValue(now.pose()), speedBiasValue(now)};
  CHECK((evaluateResidual(fej, current) - evaluateResidual(factor, current)).norm() == 0.0);
  // Jacobians: those of the factor with the pose at its first estimate, speed_bias current.
  const std::vector<MatX> J_fej = test::analyticTangentJacobians(fej, current);
  const std::vector<MatX> J_mixed = test::analyticTangentJacobians(factor, {pose_first, speedBiasValue(now)});
  const std::vector<MatX> J_now = test::analyticTangentJacobians(factor, current);
  for (std::size_t i = 0; i < 2; ++i) CHECK((J_fej[i] - J_mixed[i]).norm() < 1e-12);
  CHECK((J_fej[0] - J_now[0]).norm() > 1e-3);
}

TEST_CASE("bearing reprojection and host factors: zero at the truth, Jacobians match numerical differentiation",
          "[ba][reprojection]") {
  std::mt19937 rng(37);
  const Pose T_I_C(Exp(Vec3(-1.2, 0.05, -1.5)), Vec3(0.1, 0.02, 0.05));
  for (int trial = 0; trial < 3; ++trial) {
    const Pose T_G_Ih = randomPose(rng);
    const Pose T_G_Ij = boxplus(T_G_Ih, (Vec6() << randomVec(rng, 0.05), randomVec(rng, 0.3)).finished());
    const Vec3 p_Ch(0.3, -0.2, 4.0 + trial);
    const Vec3 p_Cj = (T_G_Ij * T_I_C).inverse() * ((T_G_Ih * T_I_C) * p_Ch);
    const Vec2 xy_h = p_Ch.head<2>() / p_Ch.z(), xy_j = p_Cj.head<2>() / p_Cj.z();
    const BearingReprojectionFactor factor(xy_j, T_I_C, 1.0 / 450.0);
    const HostBearingFactor host(xy_h, 1.0 / 450.0);
    const VecX abr = (VecX(3) << xy_h, 1.0 / p_Ch.z()).finished();
    CHECK(evaluateResidual(factor, {poseValue(T_G_Ih), poseValue(T_G_Ij), vectorValue(abr)}).norm() < 1e-9);
    CHECK(evaluateResidual(host, {vectorValue(abr)}).norm() < 1e-12);
    CHECK(factor.targetDepth(poseValue(T_G_Ih).x.data(), poseValue(T_G_Ij).x.data(), abr.data()) == Approx(p_Cj.z()));
    const VecX off = abr + Vec3(0.01, -0.02, 0.03);
    checkFactorJacobians(factor, {poseValue(T_G_Ih), poseValue(T_G_Ij), vectorValue(off)}, 1e-4, 1e-5, "bearing reprojection");
    checkFactorJacobians(host, {vectorValue(off)}, 1e-6, 1e-6, "host bearing");
  }
}

TEST_CASE("capture-time reprojection: zero at the true t_d, Jacobians match numerical differentiation",
          "[ba][reprojection][camera_time_offset]") {
  std::mt19937 rng(41);
  const Pose T_I_C(Exp(Vec3(-1.2, 0.05, -1.5)), Vec3(0.1, 0.02, 0.05));
  const double t_d = 0.035;
  for (int trial = 0; trial < 3; ++trial) {
    // Key poses at the stamps; the capture poses t_d later at constant w_I, v_G_I.
    const Pose T_G_Ih = randomPose(rng);
    const Pose T_G_Ij = boxplus(T_G_Ih, (Vec6() << randomVec(rng, 0.05), randomVec(rng, 0.3)).finished());
    const Vec6 J_h = (Vec6() << randomVec(rng, 0.5), randomVec(rng, 1.0)).finished();
    const Vec6 J_j = (Vec6() << randomVec(rng, 0.5), randomVec(rng, 1.0)).finished();
    auto capture = [t_d](const Pose& T, const Vec6& J) {
      return Pose(T.R * Exp(Vec3(J.head<3>() * t_d)), T.p + J.tail<3>() * t_d);
    };
    const Pose C_h = capture(T_G_Ih, J_h), C_j = capture(T_G_Ij, J_j);
    const Vec3 p_Ch(0.3, -0.2, 4.0 + trial);
    const Vec3 p_Cj = (C_j * T_I_C).inverse() * ((C_h * T_I_C) * p_Ch);
    const Vec2 xy_h = p_Ch.head<2>() / p_Ch.z(), xy_j = p_Cj.head<2>() / p_Cj.z();
    const VecX abr = (VecX(3) << xy_h, 1.0 / p_Ch.z()).finished();
    const CaptureTimeReprojection factor(std::make_unique<BearingReprojectionFactor>(xy_j, T_I_C, 1.0 / 450.0), J_h, J_j);
    const BlockValue at_truth = vectorValue(VecX::Constant(1, t_d));
    CHECK(evaluateResidual(factor, {poseValue(T_G_Ih), poseValue(T_G_Ij), vectorValue(abr), at_truth}).norm() < 1e-9);
    // At t_d = 0 it is the plain factor on the key poses, which sees the motion as an error.
    const BearingReprojectionFactor plain(xy_j, T_I_C, 1.0 / 450.0);
    const VecX r0 = evaluateResidual(factor, {poseValue(T_G_Ih), poseValue(T_G_Ij), vectorValue(abr), vectorValue(VecX::Zero(1))});
    CHECK((r0 - evaluateResidual(plain, {poseValue(T_G_Ih), poseValue(T_G_Ij), vectorValue(abr)})).norm() < 1e-12);
    CHECK(r0.norm() > 1.0);
    const VecX off = abr + Vec3(0.01, -0.02, 0.03);
    checkFactorJacobians(factor, {poseValue(T_G_Ih), poseValue(T_G_Ij), vectorValue(off), vectorValue(VecX::Constant(1, 0.02))},
                         1e-4, 1e-5, "capture-time reprojection");
    // The inverse-depth factor (rho alone) inside, too.
    const CaptureTimeReprojection rho_only(std::make_unique<ReprojectionFactor>(xy_h, xy_j, T_I_C, 1.0 / 450.0), J_h, J_j);
    checkFactorJacobians(rho_only, {poseValue(T_G_Ih), poseValue(T_G_Ij), vectorValue(VecX::Constant(1, 0.9 / p_Ch.z())),
                                    vectorValue(VecX::Constant(1, -0.03))},
                         1e-4, 1e-5, "capture-time inverse-depth reprojection");
  }
}

TEST_CASE("linear cost term: the given gradient at any point, Jacobian matches numerical differentiation", "[ba][odometry]") {
  const Vec5 gradient = (Vec5() << 0.3, -1.2, 0.0, 2.5, 0.7).finished();
  const Vec5 x_ref = (Vec5() << 0.0, 0.28, -0.28, 1.0, 1.0).finished();
  const LinearCostTerm term(gradient, x_ref);
  for (const Vec5& dx : {Vec5(Vec5::Zero()), Vec5((Vec5() << 0.01, -0.02, 0.03, -0.05, 0.04).finished())}) {
    const Vec5 x = x_ref + dx;
    checkFactorJacobians(term, {vectorValue(x)}, 1e-6, 1e-6, "linear cost");
    // The cost's gradient e * de/dx: the given one, up to the 1e-6 curvature.
    const VecX e = evaluateResidual(term, {vectorValue(x)});
    const std::vector<MatX> J = skidvio::test::analyticTangentJacobians(term, {vectorValue(x)});
    const Vec5 cost_gradient = J[0].transpose() * e;
    CHECK((cost_gradient - gradient).norm() < 1e-5 * gradient.norm());
  }
}

TEST_CASE("common-mode compensation gradient cancels the filter's expected bias term", "[ba][odometry]") {
  // The filter's correction with P_x_xi = I and S = W^-1 is G^T W g sigma_c^2,
  // the spurious expected xi gradient of the factor; the BA's term is its negative.
  std::vector<WheelSample> wheels;
  for (int i = 0; i <= 20; ++i) wheels.push_back({fromSeconds(i / 100.0), 0.9, 1.1});
  Xi xi_lin;
  xi_lin << 0.02, 0.30, -0.29, 0.95, 0.97;
  OdometryNoise noise;
  OdometryIncrement inc = preintegrateWheels(wheels, 0, fromSeconds(0.2), xi_lin, noise);
  inc.t_begin_ns = 0;
  inc.t_end_ns = fromSeconds(0.2);
  const Vec2 o = denoisedSpeeds(wheels, inc, Log(inc.T_Ob_Oe.R).z());
  const CommonModeSpeedNoise cm = commonModeSpeedNoise(inc, o, noise.speed_density);
  const OdometryFactor factor(inc, Pose(), 1e-3);
  const Mat6 W = factor.sqrtInformation().transpose() * factor.sqrtInformation();
  const VecX filter_correction = commonModeBiasCorrection(MatX::Identity(5, 5), W.inverse(), cm);
  const Vec5 gradient = commonModeCompensationGradient(cm, factor.sqrtInformation());
  REQUIRE(gradient.norm() > 0.0);
  CHECK((gradient + filter_correction).norm() < 1e-9 * gradient.norm());
  // Both alphas' gradients point the same way (the bias shrinks them together).
  CHECK(gradient(XiIndex::alpha_l) * gradient(XiIndex::alpha_r) > 0.0);
}
