#include "ba_test.h"

#include <random>

#include "factor_check.h"
#include "filter/odometry_preintegrator.h"
#include "tools/ba/ba_parameters.h"
#include "tools/ba/imu_factor.h"
#include "tools/ba/marginalization.h"
#include "tools/ba/odometry_factor.h"
#include "tools/ba/pose_manifold.h"
#include "tools/ba/random_walk_factors.h"
#include "tools/ba/reprojection_factor.h"

using namespace skidvio;
using namespace skidvio::ba;

namespace {

const PoseManifold kPoseManifold;

// Three keyframes of a robot driving 0.4 s apart, with IMU, odometry, xi
// walk and one landmark hosted in keyframe 0 and seen by 1 and 2; a Gaussian
// prior on keyframe 0. The estimates are perturbed off the measurements so
// every factor has a residual (and the prior a gradient).
struct SmallWindow {
  struct Keyframe {
    double pose[7], speed_bias[9], xi[5];
  };
  Keyframe kf[3];
  double rho = 0.25;
  Pose T_I_O = Pose(Exp(Vec3(0.0, 0.0, 0.1)), Vec3(-0.1, 0.0, -0.3));
  Pose T_I_C = Pose(Exp(Vec3(-1.2, 0.0, -1.5)), Vec3(0.1, 0.0, 0.05));
  std::vector<std::unique_ptr<ceres::CostFunction>> factors;
  std::unique_ptr<LinearPrior> prior0;
  std::vector<ResidualTerm> terms;

  ParameterBlock pose(int k) { return {kf[k].pose, 7, &kPoseManifold}; }
  ParameterBlock sb(int k) { return {kf[k].speed_bias, 9}; }
  ParameterBlock xi(int k) { return {kf[k].xi, 5}; }

  SmallWindow() {
    std::mt19937 rng(29);
    std::normal_distribution<double> n(0.0, 1.0);
    PropagatorParams params;
    const ImuPropagator propagator(params);
    std::vector<ImuSample> imu;
    std::vector<WheelSample> wheels;
    for (int i = 0; i <= 200; ++i) {
      const double t = i / 200.0;
      imu.push_back({fromSeconds(t), Vec3(0.0, 0.0, 0.3), Vec3(0.2 * std::sin(t), 0.3, 9.81)});
      if (i % 2 == 0) wheels.push_back({fromSeconds(t), 0.9, 1.1});
    }
    const Xi xi0 = (Xi() << 0.02, 0.3, -0.28, 0.95, 0.93).finished();
    ImuState x;
    x.v_G_I = Vec3(1.0, 0.0, 0.0);
    for (int k = 0; k < 3; ++k) {
      const TimeNs t = fromSeconds(0.4 * k);
      if (k > 0) x = propagator.predictMean(x, imu, fromSeconds(0.4 * (k - 1)), t);
      ImuState noisy = x;
      noisy.R_G_I = x.R_G_I * Exp(Vec3(n(rng), n(rng), n(rng)) * 0.01);
      noisy.p_G_I += Vec3(n(rng), n(rng), n(rng)) * 0.02;
      noisy.v_G_I += Vec3(n(rng), n(rng), n(rng)) * 0.02;
      imuStateToParams(noisy, kf[k].pose, kf[k].speed_bias);
      Eigen::Map<Xi>{kf[k].xi} = xi0 + Xi::Constant(0.005 * k);
    }
    for (int k = 1; k < 3; ++k) {
      const TimeNs t0 = fromSeconds(0.4 * (k - 1)), t1 = fromSeconds(0.4 * k);
      factors.push_back(std::make_unique<ImuFactor>(preintegrateImu(propagator, imu, t0, t1, Vec3::Zero(), Vec3::Zero()),
                                                    propagator.gravity()));
      terms.push_back({factors.back().get(), nullptr, {pose(k - 1), sb(k - 1), pose(k), sb(k)}});
      factors.push_back(std::make_unique<OdometryFactor>(preintegrateWheels(wheels, t0, t1, xi0, OdometryNoise()), T_I_O));
      terms.push_back({factors.back().get(), nullptr, {pose(k - 1), xi(k - 1), pose(k)}});
      factors.push_back(std::make_unique<XiRandomWalkFactor>(Vec5::Constant(1e-3), 0.4));
      terms.push_back({factors.back().get(), nullptr, {xi(k - 1), xi(k)}});
    }
    // A landmark 4 m ahead of keyframe 0's camera.
    const Vec3 p_C0(0.2, -0.1, 4.0);
    const Vec3 p_G = (poseFromParams(kf[0].pose) * T_I_C) * p_C0;
    rho = 1.0 / p_C0.z() * 1.05;
    for (int k = 1; k < 3; ++k) {
      const Vec3 p_Ck = (poseFromParams(kf[k].pose) * T_I_C).inverse() * p_G;
      factors.push_back(std::make_unique<ReprojectionFactor>(p_C0.head<2>() / p_C0.z(),
                                                             p_Ck.head<2>() / p_Ck.z() + Vec2(0.002, -0.001), T_I_C,
                                                             1.0 / 450.0));
      terms.push_back({factors.back().get(), nullptr, {pose(0), pose(k), {&rho, 1}}});
    }
    MatX C = MatX::Identity(15, 15) * 1e-4;
    prior0 = gaussianPrior({pose(0), sb(0)}, C);
    // Move keyframe 0 off the prior's mean so the prior has a gradient.
    const Vec6 d = (Vec6() << 0.003, -0.002, 0.001, 0.01, 0.02, -0.01).finished();
    double moved[7];
    kPoseManifold.Plus(kf[0].pose, d.data(), moved);
    std::copy(moved, moved + 7, kf[0].pose);
    terms.push_back(prior0->term());
  }
};

// The dense system of the terms from central-difference Jacobians, blocks in `order`.
void denseSystem(const std::vector<ResidualTerm>& terms, const std::vector<ParameterBlock>& order, MatX* H, VecX* g) {
  std::vector<int> offset;
  int dim = 0;
  for (const ParameterBlock& b : order) offset.push_back(dim), dim += b.tangentSize();
  *H = MatX::Zero(dim, dim);
  *g = VecX::Zero(dim);
  for (const ResidualTerm& t : terms) {
    std::vector<test::BlockValue> values;
    for (const ParameterBlock& b : t.blocks) values.push_back({std::vector<double>(b.x, b.x + b.ambient_size), b.manifold});
    const VecX r = test::evaluateResidual(*t.cost, values);
    std::vector<MatX> J;
    std::vector<int> where;
    for (std::size_t i = 0; i < t.blocks.size(); ++i) {
      J.push_back(test::numericTangentJacobian(*t.cost, values, i));
      int idx = -1;
      for (std::size_t k = 0; k < order.size(); ++k)
        if (order[k].x == t.blocks[i].x) idx = static_cast<int>(k);
      REQUIRE(idx >= 0);
      where.push_back(idx);
    }
    for (std::size_t i = 0; i < J.size(); ++i) {
      g->segment(offset[where[i]], J[i].cols()) += J[i].transpose() * r;
      for (std::size_t k = 0; k < J.size(); ++k)
        H->block(offset[where[i]], offset[where[k]], J[i].cols(), J[k].cols()) += J[i].transpose() * J[k];
    }
  }
}

std::vector<ResidualTerm> termsTouching(const std::vector<ResidualTerm>& terms, const std::vector<double*>& blocks) {
  std::vector<ResidualTerm> out;
  for (const ResidualTerm& t : terms) {
    bool touches = false;
    for (const ParameterBlock& b : t.blocks)
      for (double* x : blocks) touches |= b.x == x;
    if (touches) out.push_back(t);
  }
  return out;
}

}  // namespace

TEST_CASE("marginalization prior equals the Schur complement of the dense information matrix", "[ba][marginalization]") {
  SmallWindow w;
  const std::vector<double*> marginalized = {w.kf[0].pose, w.kf[0].speed_bias, w.kf[0].xi, &w.rho};
  const std::vector<ResidualTerm> touching = termsTouching(w.terms, marginalized);
  const std::unique_ptr<LinearPrior> prior = marginalize(touching, marginalized, nullptr);
  // The prior is over what the marginalized blocks touched: poses 1 and 2, speed_bias 1, xi 1.
  REQUIRE(prior->blocks().size() == 4);

  std::vector<ParameterBlock> order = {w.pose(0), w.sb(0), w.xi(0), {&w.rho, 1}};
  for (const ParameterBlock& b : prior->blocks()) order.push_back(b);
  MatX H;
  VecX g;
  denseSystem(touching, order, &H, &g);
  const int n_m = 6 + 9 + 5 + 1;
  const int n_k = static_cast<int>(H.rows()) - n_m;
  const MatX H_mm_inv = H.topLeftCorner(n_m, n_m).inverse();
  const MatX H_schur = H.bottomRightCorner(n_k, n_k) - H.bottomLeftCorner(n_k, n_m) * H_mm_inv * H.topRightCorner(n_m, n_k);
  const VecX g_schur = g.tail(n_k) - H.bottomLeftCorner(n_k, n_m) * H_mm_inv * g.head(n_m);

  const MatX H_prior = prior->information();
  const VecX g_prior = prior->jacobian().transpose() * prior->r0();
  INFO("H scale " << H_schur.cwiseAbs().maxCoeff());
  test::requireJacobianNear(H_prior, H_schur, 1e-6 * H_schur.cwiseAbs().maxCoeff(), 1e-5, "prior information");
  test::requireJacobianNear(g_prior, g_schur, 1e-6 * g_schur.cwiseAbs().maxCoeff(), 1e-5, "prior gradient");
}

TEST_CASE("marginal covariance of a window equals the inverse of its dense information matrix", "[ba][marginalization]") {
  SmallWindow w;
  // A weak prior on the other keyframes makes the whole system full rank.
  const std::unique_ptr<LinearPrior> weak =
      gaussianPrior({w.pose(1), w.sb(1), w.xi(1), w.pose(2), w.sb(2), w.xi(2)}, MatX::Identity(40, 40));
  std::vector<ResidualTerm> terms = w.terms;
  terms.push_back(weak->term());
  const MatX C = marginalCovariance(terms, {w.kf[2].pose, w.kf[2].xi});
  std::vector<ParameterBlock> order = {w.pose(2), w.xi(2), w.pose(0), w.sb(0), w.xi(0), {&w.rho, 1},
                                       w.pose(1), w.sb(1), w.xi(1), w.sb(2)};
  MatX H;
  VecX g;
  denseSystem(terms, order, &H, &g);
  const MatX C_dense = H.inverse().topLeftCorner(11, 11);
  test::requireJacobianNear(C, C_dense, 1e-9, 1e-4, "covariance of pose 2 and xi 2");
}

TEST_CASE("marginalization prior: linear in the tangent with its Jacobian fixed, FEJ point kept", "[ba][marginalization]") {
  SmallWindow w;
  const std::vector<double*> first = {w.kf[0].pose, w.kf[0].speed_bias, w.kf[0].xi, &w.rho};
  const std::unique_ptr<LinearPrior> prior1 = marginalize(termsTouching(w.terms, first), first, nullptr);
  const std::vector<double> pose2_lin(w.kf[2].pose, w.kf[2].pose + 7);
  REQUIRE(prior1->linearizationPointOf(w.kf[2].pose));
  CHECK(*prior1->linearizationPointOf(w.kf[2].pose) == pose2_lin);

  // Move keyframe 2 (as a solve would): the prior's residual moves by J dx, its Jacobian stays.
  const Vec6 d = (Vec6() << 0.01, -0.02, 0.005, 0.1, -0.05, 0.02).finished();
  double moved[7];
  kPoseManifold.Plus(w.kf[2].pose, d.data(), moved);
  std::copy(moved, moved + 7, w.kf[2].pose);
  std::vector<test::BlockValue> values;
  for (const ParameterBlock& b : prior1->blocks()) values.push_back({std::vector<double>(b.x, b.x + b.ambient_size), b.manifold});
  const VecX r = test::evaluateResidual(*prior1, values);
  int offset = 0;
  for (const ParameterBlock& b : prior1->blocks()) {
    if (b.x == w.kf[2].pose) break;
    offset += b.tangentSize();
  }
  const VecX expected = prior1->r0() + prior1->jacobian().middleCols(offset, 6) * d;
  CHECK((r - expected).norm() < 1e-9 * (1.0 + expected.norm()));
  const std::vector<MatX> J = test::analyticTangentJacobians(*prior1, values);
  for (std::size_t i = 0; i < prior1->blocks().size(); ++i) {
    int o = 0;
    for (std::size_t k = 0; k < i; ++k) o += prior1->blocks()[k].tangentSize();
    CHECK((J[i] - prior1->jacobian().middleCols(o, prior1->blocks()[i].tangentSize())).norm() < 1e-12);
  }

  // Marginalizing keyframe 1 next keeps keyframe 2's first linearization point, not its moved value.
  // The terms left: those not marginalized into prior 1, and prior 1.
  std::vector<ResidualTerm> rest = {prior1->term()};
  for (const ResidualTerm& t : w.terms)
    if (termsTouching({t}, first).empty()) rest.push_back(t);
  const std::vector<double*> second = {w.kf[1].pose, w.kf[1].speed_bias, w.kf[1].xi};
  const std::unique_ptr<LinearPrior> prior2 = marginalize(termsTouching(rest, second), second, prior1.get());
  REQUIRE(prior2->linearizationPointOf(w.kf[2].pose));
  CHECK(*prior2->linearizationPointOf(w.kf[2].pose) == pose2_lin);
  REQUIRE(prior2->linearizationPointOf(w.kf[2].speed_bias));
  // speed_bias 2 was not in prior 1: its point is its current value.
  CHECK(*prior2->linearizationPointOf(w.kf[2].speed_bias) ==
        std::vector<double>(w.kf[2].speed_bias, w.kf[2].speed_bias + 9));
}
