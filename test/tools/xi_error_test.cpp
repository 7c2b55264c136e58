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
