#include <catch2/catch.hpp>

#include <cmath>

#include "tools/eval/xi_error.h"

using namespace skidvio;

namespace {

const Xi kXi0 = (Xi() << 0.02, 0.30, -0.28, 0.95, 1.05).finished();

}  // namespace

TEST_CASE("xi error: fraction inside the 3-sigma envelope and the time it stays inside", "[eval]") {
  // Truth: X_v ramps linearly from 0.02 to 1.02 over 10 s (two rows); the rest constant.
  std::vector<StampedXi> truth(2);
  truth[0].t_ns = fromSeconds(0.0);
  truth[0].xi = kXi0;
  truth[1].t_ns = fromSeconds(10.0);
  truth[1].xi = kXi0;
  truth[1].xi(0) += 1.0;
  // Ten keyframes at 0.5 s, 1.5 s, ...; sigma 0.01 everywhere, so inside means |e| <= 0.03.
  const double x_errors[10] = {0.05, -0.04, 0.02, 0.0, 0.01, -0.029, 0.035, 0.0, 0.0, -0.01};
  std::vector<StampedXi> est;
  for (int i = 0; i < 10; ++i) {
    StampedXi e;
    const double t = 0.5 + i;
    e.t_ns = fromSeconds(t);
    e.xi = kXi0;
    e.xi(0) += 0.1 * t + x_errors[i];  // the truth interpolated at t, plus the error
    e.xi(3) += (i % 2 ? 1.0 : -1.0) * 0.01;  // alpha_l: one sigma off, always inside
    e.sigma = Vec5::Constant(0.01);
    est.push_back(e);
  }
  const XiError x = xiError(est, truth);
  REQUIRE(x.count == 10);
  CHECK(x.skipped == 0);
  const XiComponentError& xv = x.components[XiIndex::X_v];
  CHECK(xv.with_sigma == 10);
  CHECK(xv.fraction_inside_3sigma == Approx(0.7));
  REQUIRE(xv.inside_since_s);
  CHECK(*xv.inside_since_s == Approx(7.0));  // keyframe 7 (7.5 s) minus the first (0.5 s)
  CHECK(xv.final_error == Approx(-0.01));
  CHECK(xv.abs_error.max == Approx(0.05));
  double sum = 0.0, sum_sq = 0.0;
  for (double e : x_errors) {
    sum += e;
    sum_sq += e * e;
  }
  CHECK(xv.mean_error == Approx(sum / 10.0));
  CHECK(xv.abs_error.rmse == Approx(std::sqrt(sum_sq / 10.0)));
  CHECK(xv.mean_normalized_error_sq == Approx(sum_sq / 10.0 / 1e-4));

  const XiComponentError& al = x.components[XiIndex::alpha_l];
  CHECK(al.fraction_inside_3sigma == 1.0);
  REQUIRE(al.inside_since_s);
  CHECK(*al.inside_since_s == 0.0);
  CHECK(al.mean_normalized_error_sq == Approx(1.0));
  CHECK(x.components[XiIndex::Y_l].abs_error.max < 1e-12);

  CHECK(x.fraction_all_inside_3sigma == Approx(0.7));
  REQUIRE(x.all_inside_since_s);
  CHECK(*x.all_inside_since_s == Approx(7.0));

  // Last keyframe outside: never settles. Keyframes beyond the truth: skipped.
  est.back().xi(0) += 1.0;
  StampedXi late = est.back();
  late.t_ns = fromSeconds(20.0);
  est.push_back(late);
  const XiError y = xiError(est, truth);
  CHECK(y.count == 10);
  CHECK(y.skipped == 1);
  CHECK_FALSE(y.components[XiIndex::X_v].inside_since_s);
  CHECK_FALSE(y.all_inside_since_s);
  CHECK(y.components[XiIndex::X_v].fraction_inside_3sigma == Approx(0.6));

  // Without sigma columns: errors only.
  for (StampedXi& e : est) e.sigma.reset();
  const XiError z = xiError(est, truth);
  CHECK(z.components[XiIndex::X_v].with_sigma == 0);
  CHECK_FALSE(z.all_inside_since_s);
  CHECK(z.components[XiIndex::X_v].abs_error.count == 10);
}

TEST_CASE("xi error against a one-row truth treats it as constant", "[eval]") {
  std::vector<StampedXi> truth(1);
  truth[0].t_ns = fromSeconds(100.0);
  truth[0].xi = kXi0;
  std::vector<StampedXi> est(3);
  for (int i = 0; i < 3; ++i) {
    est[static_cast<std::size_t>(i)].t_ns = fromSeconds(i);
    est[static_cast<std::size_t>(i)].xi = kXi0 + Xi::Constant(0.01 * i);
  }
  const XiError x = xiError(est, truth);
  CHECK(x.count == 3);
  CHECK(x.components[XiIndex::Y_r].final_error == Approx(0.02));
}

TEST_CASE("xi error: fraction inside 3 sigma after the settling time, counted from the first keyframe", "[eval]") {
  // Constant truth from 0 s; the first compared keyframe is at 2 s, so with
  // settle_s = 30 the settled keyframes are those at >= 32 s (31 s is not).
  std::vector<StampedXi> truth(2);
  truth[0].t_ns = fromSeconds(0.0);
  truth[1].t_ns = fromSeconds(100.0);
  truth[0].xi = truth[1].xi = kXi0;
  // Y_l error per keyframe against 3 sigma = 0.03: out, out, in, out | in, out, in, in.
  const double t_s[8] = {2.0, 10.0, 20.0, 31.0, 32.0, 40.0, 50.0, 60.0};
  const double y_errors[8] = {0.2, -0.05, 0.01, 0.04, -0.029, 0.031, 0.0, -0.02};
  std::vector<StampedXi> est;
  for (int i = 0; i < 8; ++i) {
    StampedXi e;
    e.t_ns = fromSeconds(t_s[i]);
    e.xi = kXi0;
    e.xi(XiIndex::Y_l) += y_errors[i];
    e.xi(XiIndex::alpha_r) += 0.02;  // inside throughout
    e.sigma = Vec5::Constant(0.01);
    est.push_back(e);
  }
  const XiError x = xiError(est, truth, 0.01, 30.0);
  REQUIRE(x.count == 8);
  CHECK(x.settle_s == 30.0);
  const XiComponentError& yl = x.components[XiIndex::Y_l];
  CHECK(yl.fraction_inside_3sigma == Approx(0.5));  // whole run: 20, 32, 50, 60 s of 8
  CHECK(yl.with_sigma_after_settle == 4);           // 32, 40, 50, 60 s
  REQUIRE(yl.fraction_inside_3sigma_after_settle);
  CHECK(*yl.fraction_inside_3sigma_after_settle == Approx(0.75));
  const XiComponentError& ar = x.components[XiIndex::alpha_r];
  REQUIRE(ar.fraction_inside_3sigma_after_settle);
  CHECK(*ar.fraction_inside_3sigma_after_settle == 1.0);

  // Settling time 0: every keyframe counts, as the whole-run fraction.
  const XiError all = xiError(est, truth, 0.01, 0.0);
  CHECK(all.components[XiIndex::Y_l].with_sigma_after_settle == 8);
  REQUIRE(all.components[XiIndex::Y_l].fraction_inside_3sigma_after_settle);
  CHECK(*all.components[XiIndex::Y_l].fraction_inside_3sigma_after_settle == Approx(0.5));

  // No keyframe after the settling time: count 0 and no fraction (neither 0 nor 1).
  const XiError none = xiError(est, truth, 0.01, 58.5);
  for (const XiComponentError& c : none.components) {
    CHECK(c.with_sigma_after_settle == 0);
    CHECK_FALSE(c.fraction_inside_3sigma_after_settle);
  }
  CHECK(none.components[XiIndex::Y_l].fraction_inside_3sigma == Approx(0.5));

  // Without sigmas there is no envelope, after the settling time either.
  for (StampedXi& e : est) e.sigma.reset();
  const XiError no_sigma = xiError(est, truth, 0.01, 30.0);
  CHECK(no_sigma.components[XiIndex::Y_l].with_sigma_after_settle == 0);
  CHECK_FALSE(no_sigma.components[XiIndex::Y_l].fraction_inside_3sigma_after_settle);
}
