#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "core/icr_model.h"
#include "core/so3.h"
#include "filter/imu_propagator.h"
#include "filter/imu_rate_predictor.h"
#include "filter/state.h"

using namespace skidvio;

namespace {

// 200 Hz samples of a tumbling, accelerating IMU (fixed seed).
std::vector<ImuSample> randomSamples(int n) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<ImuSample> out;
  for (int i = 0; i < n; ++i) {
    ImuSample s;
    s.t_ns = 1'000'000'000 + i * TimeNs{5'000'000};
    s.w_m = Vec3(0.3, -0.5, 1.2) + 0.2 * Vec3(noise(rng), noise(rng), noise(rng));
    s.a_m = Vec3(0.5, 0.2, 9.81) + 0.5 * Vec3(noise(rng), noise(rng), noise(rng));
    out.push_back(s);
  }
  return out;
}

ImuState someState() {
  ImuState x;
  x.R_G_I = Exp(Vec3(0.1, -0.2, 0.3));
  x.p_G_I = Vec3(1.0, 2.0, 0.5);
  x.v_G_I = Vec3(0.8, -0.1, 0.05);
  x.b_g = Vec3(0.01, -0.02, 0.005);
  x.b_a = Vec3(0.05, -0.03, 0.02);
  return x;
}

double distance(const ImuState& a, const ImuState& b) { return boxminus(a, b).norm(); }

}  // namespace

TEST_CASE("IMU-rate prediction: incremental, sample by sample, equals one propagation from the filter", "[imu_rate]") {
  const ImuPropagator propagator{PropagatorParams()};
  const std::vector<ImuSample> all = randomSamples(200);
  const ImuState x_filter = someState();
  const TimeNs t_filter = all[3].t_ns + 2'500'000;  // between two samples, as a keyframe time may be
  ImuRatePredictor predictor;
  std::vector<ImuSample> buffer(all.begin(), all.begin() + 4);
  for (std::size_t i = 4; i < all.size(); ++i) {
    buffer.push_back(all[i]);
    const ImuState& x = predictor.predict(x_filter, t_filter, buffer, propagator);
    REQUIRE(predictor.timeNs() == all[i].t_ns);
    const ImuState direct = propagator.predictMean(x_filter, buffer, t_filter, all[i].t_ns);
    REQUIRE(distance(x, direct) < 1e-12);
  }
  // It did move: a second of tumbling is far from the start.
  CHECK(distance(predictor.predict(x_filter, t_filter, buffer, propagator), x_filter) > 0.5);
  // The same call again changes nothing (no new sample).
  const ImuState again = predictor.predict(x_filter, t_filter, buffer, propagator);
  CHECK(distance(again, propagator.predictMean(x_filter, buffer, t_filter, all.back().t_ns)) < 1e-12);
}

TEST_CASE("IMU-rate prediction restarts from the filter after an update", "[imu_rate]") {
  const ImuPropagator propagator{PropagatorParams()};
  const std::vector<ImuSample> all = randomSamples(60);
  ImuRatePredictor predictor;
  const ImuState x0 = someState();
  std::vector<ImuSample> buffer(all.begin(), all.begin() + 30);
  predictor.predict(x0, all[0].t_ns, buffer, propagator);

  SECTION("an update at a later time (a keyframe)") {
    ImuState x1 = predictor.predict(x0, all[0].t_ns, buffer, propagator);
    x1.p_G_I += Vec3(0.1, 0.0, 0.0);  // the update's correction
    buffer.push_back(all[30]);
    const ImuState& x = predictor.predict(x1, all[29].t_ns, buffer, propagator);
    CHECK(distance(x, propagator.predictMean(x1, buffer, all[29].t_ns, all[30].t_ns)) < 1e-12);
  }
  SECTION("an update at the same time (a zero-velocity update, a reset)") {
    ImuState x1 = x0;
    x1.v_G_I.setZero();
    buffer.push_back(all[30]);
    const ImuState& x = predictor.predict(x1, all[0].t_ns, buffer, propagator);
    CHECK(distance(x, propagator.predictMean(x1, buffer, all[0].t_ns, all[30].t_ns)) < 1e-12);
    CHECK(distance(x, propagator.predictMean(x0, buffer, all[0].t_ns, all[30].t_ns)) > 0.01);
  }
  SECTION("the filter ahead of the latest sample: its own mean and time") {
    const TimeNs t_ahead = all[29].t_ns + 3'000'000;
    const ImuState& x = predictor.predict(x0, t_ahead, buffer, propagator);
    CHECK(predictor.timeNs() == t_ahead);
    CHECK(distance(x, x0) == 0.0);
  }
  CHECK_THROWS_AS(predictor.predict(x0, all[0].t_ns, {}, propagator), std::invalid_argument);
}

TEST_CASE("IMU-rate covariance: incremental, equals the filter's own propagation of the IMU block", "[imu_rate]") {
  // Without FEJ, Phi is evaluated at the current estimates, which is what the
  // predictor uses: the IMU block must agree with a full-state propagation.
  PropagatorParams params;
  params.use_fej = false;
  const ImuPropagator propagator(params);
  const std::vector<ImuSample> all = randomSamples(80);
  StateInit init;
  init.t_ns = all[2].t_ns + 1'000'000;
  init.imu = someState();
  Mat15 P0 = Mat15::Identity() * 1e-3;
  P0(0, 3) = P0(3, 0) = 2e-4;  // a correlation, so the block structure matters
  init.P_imu = P0;
  init.xi = differentialDriveXi(0.5);
  init.P_xi = Mat5::Identity() * 1e-4;
  State state(init);

  ImuRatePredictor predictor;
  std::vector<ImuSample> buffer(all.begin(), all.begin() + 3);
  Mat15 P = P0;
  for (std::size_t i = 3; i < all.size(); ++i) {
    buffer.push_back(all[i]);
    predictor.predict(init.imu, init.t_ns, buffer, propagator);
    P = predictor.covariance(P0, buffer, propagator);
  }
  propagator.propagate(state, buffer, all.back().t_ns);
  const MatX P_filter = state.covarianceOf({State::imuBlock()});
  CHECK((P - P_filter).norm() < 1e-9 * P_filter.norm());
  CHECK((P - P0).norm() > 10.0 * 1e-9 * P_filter.norm());  // it did grow
  CHECK((P - P.transpose()).norm() == 0.0);
}
